// An extrusion scaled unevenly where a slice's quads do not bound the
// hull of its ends (tests/test_openscad.c, test_scale): the scale turns
// the normals of a finely stepped curve's sides past those of their
// neighbours, so OpenSCAD's mesh of each slice is not convex there, and
// is not the hull less the folds.  A long side ends on the curve, as a
// glyph's ascender on its bowl.  scale_fan.stl is OpenSCAD's own mesh of
// the same model (openscad -o scale_fan.stl scale_fan.scad).
linear_extrude(height = 6, scale = [1, 2.5])
	polygon(concat([[0, 12]], [for (a = [120 : 15 : 420]) [5 * cos(a), 5 * sin(a)]]));
