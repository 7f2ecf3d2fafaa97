// Twisted extrusions as OpenSCAD meshes them (tests/test_openscad.c,
// test_twist): each side's quad split along its shorter diagonal, which
// folds the side inwards where the convex hull would not.  twist.stl is
// OpenSCAD's own mesh of the same model (openscad -o twist.stl
// twist.scad).
// a side near the axis folds (facing the camera), and a side along a
// radius splits by OpenSCAD's rule for equal diagonals
linear_extrude(height = 10, twist = 20, slices = 1)
	translate([-10, 0]) square(5);
// a pocket (the L) and a hole, turned the other way in 3 slices
translate([0, 20, 0]) linear_extrude(height = 12, twist = -45, slices = 3)
	polygon(points = [[0, 0], [12, 0], [12, 3], [3, 3], [3, 10], [0, 10],
	                  [5, 1], [9, 1], [9, 2], [5, 2]],
	        paths = [[0, 1, 2, 3, 4, 5], [6, 7, 8, 9]]);
