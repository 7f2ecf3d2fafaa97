// Every form of the three primitives, each moved apart.
sphere(r = 1);
translate([3, 0, 0]) sphere(d = 3);
translate([6, 0, 0]) cube(2);
translate([9, 0, 0]) cube([1, 2, 3], center = true);
translate([0, 4, 0]) cylinder(h = 2, r = 1);
translate([3, 4, 0]) cylinder(h = 2, d = 1.5, center = true);
translate([6, 4, 0]) cylinder(h = 3, r1 = 1, r2 = 0.5);
translate([9, 4, 0]) cylinder(h = 2, r1 = 1, r2 = 0);                 // apex at the top
translate([12, 4, 0]) cylinder(h = 2, d1 = 0, d2 = 2, center = true); // apex at the bottom
translate([0, 8, 0]) cylinder(3, 1, 1);                                // positional h, r1, r2
translate([3, 8, 0]) cube(1.5, true);                                  // positional size, center
