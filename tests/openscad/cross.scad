// Paths that cross, offset (tests/test_openscad.c, test_cross): OpenSCAD
// fills a polygon() even-odd where it makes it (Clipper's union,
// pftEvenOdd), before any offset, extrusion or boolean sees it, so
// offset() moves the outline of that fill, not the raw path.  cross.stl
// is OpenSCAD's own mesh of this model (openscad -o cross.stl
// cross.scad).  The fills alone touch themselves where the paths cross,
// which OpenSCAD cannot mesh; test_cross checks those against their
// pieces.
// a pentagram, its middle a hole, offset outwards and inwards
linear_extrude(height = 2) offset(r = 0.3, $fn = 16)
	polygon([for (i = [0:4]) 3 * [cos(90 + 144 * i), sin(90 + 144 * i)]]);
translate([8, 0, 0]) linear_extrude(height = 2) offset(delta = -0.2)
	polygon([for (i = [0:4]) 3 * [cos(90 + 144 * i), sin(90 + 144 * i)]]);
// two paths that cross (their overlap a hole), offset outwards
translate([12, -2, 0]) linear_extrude(height = 3) offset(delta = 0.25)
	polygon(points = [[0, 0], [3, 0], [3, 3], [0, 3], [1, 1], [5, 1], [5, 2], [1, 2]],
	        paths = [[0, 1, 2, 3], [4, 5, 6, 7]]);
// a zigzag closed by a side that crosses it, offset three times
translate([0, 6, 0]) linear_extrude(height = 1) offset(r = 1, $fn = 12)
	offset(r = -2, $fn = 12) offset(delta = 1)
	polygon([for (i = [0:7]) [i * 3, i % 2 ? 0 : 8]]);
