// A 2D difference extruded with an uneven scale (tests/test_openscad.c,
// test_scale): OpenSCAD meshes the difference's outline, with a vertex
// where the two circles cross, and the scale bends each side's quads, so
// the extrusion is not the difference of the circles' extrusions.
// scale_bool.stl is OpenSCAD's own mesh of the same model (openscad -o
// scale_bool.stl scale_bool.scad).
linear_extrude(height = 4, center = true, scale = [2, 1])
	difference() { circle(6, $fn = 24); translate([3, 1]) circle(5, $fn = 24); }
