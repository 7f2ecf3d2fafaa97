// hull, minkowski and offset made exactly: a rounded box (a cube grown
// by a sphere), a capsule of two spheres of different radii, a plate
// with rounded corners (offset of a square), the hull of four upright
// cylinders (a rounded slab); $fn = 48 makes them round (more than the
// facets rule's 12 sides).
minkowski() { cube([20, 15, 10]); sphere(2, $fn = 48); }
translate([0, 30, 0]) hull() { sphere(3, $fn = 48); translate([20, 0, 5]) sphere(1.5, $fn = 48); }
translate([0, -20, 0]) linear_extrude(height = 3) offset(r = 2, $fn = 48) square([10, 5]);
translate([30, -20, 0]) hull() for (x = [0, 10], y = [0, 6]) translate([x, y, 0]) cylinder(r = 2, h = 4, $fn = 48);
