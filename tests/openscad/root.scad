// '!': only the first subtree marked so is the model, without the
// transforms above it.
cube(5);
translate([10, 0, 0]) {
	sphere(3);
	!rotate([0, 0, 90]) difference() {
		cube([2, 1, 1]);
		translate([1, 0.5, 0]) cylinder(h = 3, r = 0.25, center = true, $fn = 32);
	}
}
!sphere(1);   // a second root: OpenSCAD warns and keeps the first
