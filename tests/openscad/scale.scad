// Extrusions scaled unevenly in x and y, as OpenSCAD meshes them
// (tests/test_openscad.c, test_scale): a side that runs along neither
// axis sweeps a quad that is not flat, split into two triangles in each
// slice; OpenSCAD 2021.01 takes $fn slices, or the diagonal of the
// farthest move of a vertex (the top against the bottom) over $fs.
// scale.stl is OpenSCAD's own mesh of the same model (openscad -o
// scale.stl scale.scad).
// a triangle: its slanted sides fold, 6 slices
linear_extrude(height = 10, scale = [2, 0.5])
	polygon([[0, 0], [4, 1], [1, 3]]);
// an L along the axes: every side a plane
translate([12, 0, 0]) linear_extrude(height = 5, scale = [0.5, 1.5])
	polygon([[0, 0], [10, 0], [10, 3], [3, 3], [3, 8], [0, 8]]);
// a hexagon off the axis, in 3 slices
translate([0, 14, 0]) linear_extrude(height = 4, scale = [1.5, 0.8], slices = 3)
	translate([3, 2]) circle(3, $fn = 6);
// an octagon less a turned square, centred
translate([16, 20, 0]) linear_extrude(height = 6, center = true, scale = [1.6, 0.7])
	difference() { circle(6, $fn = 8); rotate(20) square(4, center = true); }
