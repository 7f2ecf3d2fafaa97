// Empty groups: nothing in a union, the empty set in a difference (as
// its first child) and in an intersection, as in OpenSCAD.
cube(1);
translate([2, 0, 0]) union() { group(); sphere(0.5); }
translate([4, 0, 0]) difference() { group(); cube(1); }
translate([6, 0, 0]) intersection() { cube(1); group(); }
translate([8, 0, 0]) difference() { cube(1); group(); }
group();
