// import of a DXF outline: layer L holds an L whose last side is
// missing (the import closes it, as OpenSCAD does), layer sq a square
// whose sides run either way.
linear_extrude(height = 2) import(file = "outline.dxf", layer = "L");
linear_extrude(height = 1) import(file = "outline.dxf", layer = "sq");
