// An STL cube with a hole (tests/test_openscad.c, test_mesh): holed.stl
// is OpenSCAD's own mesh of a 10 mm cube less the notch of an octagonal
// cylinder of radius 2 about the z axis (not convex); this imports it as
// a model does, and holed.csg is OpenSCAD's export of this file.
import("holed.stl");
