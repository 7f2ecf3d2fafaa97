// linear_extrude: a non-convex letter L, a tapered square with a hole
// off the axis (a sheared cone), a disc off the axis widening upwards
// ($fn = 48 makes them round: more than the facets rule's 12 sides).
linear_extrude(height = 5)
	polygon([[0, 0], [10, 0], [10, 3], [3, 3], [3, 12], [0, 12]]);
translate([15, 0, 0])
	linear_extrude(height = 6, scale = 0.5, center = true)
		difference() { square(10); translate([5, 5]) circle(2, $fn = 48); }
translate([0, 20, 0])
	linear_extrude(height = 4, scale = 1.5) translate([3, 3]) circle(3, $fn = 48);
