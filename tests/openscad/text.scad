// Text: glyph outlines of DejaVu Sans (fonts-dejavu-core), extruded.
// text.dxf is OpenSCAD's own polygonization of the same 2D text
// (openscad -o text.dxf text2d.scad); the test extrudes both.  The last
// line is kerned (AV, VA, AT, To) and has a ligature (fi): HarfBuzz shapes
// it, as in OpenSCAD.
linear_extrude(height = 2)
	text("vecino 8", size = 10, font = "DejaVu Sans", halign = "center", valign = "center", $fn = 16);
translate([0, -20, 0]) linear_extrude(height = 2)
	text("Bo", size = 8, font = "DejaVu Sans:style=Bold", spacing = 1.2, halign = "right", valign = "top");
translate([0, -40, 0]) linear_extrude(height = 2)
	text("AVATAR fi To.", size = 10, font = "DejaVu Sans", $fn = 16);
