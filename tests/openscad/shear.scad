// A shear, which only multmatrix can write, next to a plain cube.
multmatrix([[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0.25, 1, 0], [0, 0, 0, 1]]) cube(2);
translate([4, 0, 0]) multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0.5, 0, 1, 0], [0, 0, 0, 1]])
	cylinder(h = 2, r = 1, $fn = 64);
