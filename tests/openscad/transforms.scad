// Each transform as OpenSCAD exports it (one multmatrix), and nested.
$fn = 48;
rotate([30, 45, 60]) cube([2, 1, 0.5]);
translate([4, 0, 0]) mirror([1, 0, 0]) cube([1, 2, 3]);
translate([0, 4, 0]) scale([1, 2, 0.5]) sphere(1);
translate([4, 4, 0]) rotate([90, 0, 0]) cylinder(h = 2, r1 = 1, r2 = 0.25, center = true);
translate([8, 4, 0]) rotate([0, 0, 45]) scale(0.5) translate([1, 1, 1]) sphere(2);
translate([0, -4, 0]) mirror([1, 1, 0]) cylinder(h = 1, r = 1);
translate([8, 0, 0]) rotate([0, 0, 90]) scale([2, 1, 1]) cube(1);
