// A hexagonal nut trap and an octagonal ball seat: $fn at most 12 means
// the polygon (vecino's facets rule), built exactly from planes.
difference() {
	cube([20, 20, 8], center = true);
	cylinder(r = 5, h = 20, center = true, $fn = 6);
	translate([0, 0, 2]) sphere(r = 3, $fn = 8);
}
