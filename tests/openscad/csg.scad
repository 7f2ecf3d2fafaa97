// Nested differences, an intersection, unions and groups.
$fn = 64;
difference() {
	cube(4, center = true);
	difference() {            // a shell cut out of the box
		sphere(2.5);
		sphere(2.25);
	}
	cylinder(h = 6, r = 0.75, center = true);
}
translate([6, 0, 0]) intersection() {
	cube(3, center = true);
	sphere(2);
	rotate([90, 0, 0]) cylinder(h = 4, r = 1.25, center = true);
}
translate([0, 6, 0]) union() {
	cylinder(h = 3, r = 1);
	translate([0, 0, 3]) cylinder(h = 1, r1 = 1, r2 = 0);
	group();                  // nothing: a union leaves it out
}
translate([6, 6, 0]) group() {
	difference() {
		cylinder(h = 2, r = 1.5);
		translate([0, 0, -1]) cylinder(h = 4, r = 1);
		translate([0, 0, 1]) rotate([0, 90, 0]) cylinder(h = 4, r = 0.5, center = true);
	}
}
