// The 2D text of text.scad, for OpenSCAD's DXF export (text.dxf).
text("vecino 8", size = 10, font = "DejaVu Sans", halign = "center", valign = "center", $fn = 16);
translate([0, -20, 0])
	text("Bo", size = 8, font = "DejaVu Sans:style=Bold", spacing = 1.2, halign = "right", valign = "top");
translate([0, -40, 0]) text("AVATAR fi To.", size = 10, font = "DejaVu Sans", $fn = 16);
