// A 2D union of overlapping squares, twisted (tests/test_openscad.c,
// test_twist): OpenSCAD meshes the union's outline, with a vertex where
// the squares' sides cross, so the twist is not the union of the
// squares' twists.  twist_bool.stl is OpenSCAD's own mesh of the same
// model (openscad -o twist_bool.stl twist_bool.scad).
linear_extrude(height = 5, twist = 60, slices = 4)
	union() { square(4); translate([2, 2]) square(4); }
