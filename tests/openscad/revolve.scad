// rotate_extrude: a bottle profile (cylinders and a cone), a ring with
// a step (the difference of cylinders), a quarter of a thick tube.
rotate_extrude()
	polygon([[0, 0], [10, 0], [10, 20], [4, 28], [4, 34], [5, 34], [5, 36], [0, 36]]);
translate([0, 30, 0]) rotate_extrude()
	polygon([[5, 0], [10, 0], [10, 10], [8, 10], [8, 2], [5, 2]]);
translate([30, 0, 0]) rotate_extrude(angle = 90) translate([5, 0]) square([5, 3]);
