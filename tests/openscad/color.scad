// Colours: names (exported as [r, g, b, a]), vectors with and without
// alpha, a colour over a coloured part (the outer one wins, as in
// OpenSCAD), and a name OpenSCAD does not know (exported as
// [-1, -1, -1, 1]: no colour).
$fn = 64;
color("red") cube(2);
translate([3, 0, 0]) color([0.2, 0.4, 0.8]) sphere(1);
translate([6, 0, 0]) color([0, 0.5, 0, 0.5]) cylinder(h = 2, r = 1);
translate([0, 3, 0]) color("orange") union() {
	cube([2, 2, 1]);
	translate([1, 1, 1]) color("blue") sphere(0.75);
}
translate([3, 3, 0]) color("nosuchcolour") cube(1.5);
translate([6, 3, 0]) color("white", 0.25) cube(1.5);
