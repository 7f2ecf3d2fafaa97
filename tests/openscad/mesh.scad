// Meshes: a polyhedron (a square pyramid, OpenSCAD's example011),
// imports of a box as STL and as OFF (convex: the planes of their
// faces).  test_openscad.c imports holed.stl (not convex) by itself.
polyhedron(points = [[10, 0, 0], [0, 10, 0], [-10, 0, 0], [0, -10, 0], [0, 0, 10]],
           faces = [[0, 1, 2, 3], [4, 1, 0], [4, 2, 1], [4, 3, 2], [4, 0, 3]]);
translate([20, 0, 0]) import("cube.stl");
translate([30, 0, 0]) import("cube.off");
