// rotate_extrude in OpenSCAD's fragments: a ring of a square profile
// in 5 (a whole turn begins on -x, so a vertex lies there and a flat
// side faces +x), and a quarter of an octagonal ring from a profile at
// x <= 0 (the mirrored profile, half a turn on: from -x to -y).
rotate_extrude($fn = 5) translate([2, 0]) square([1, 2]);
translate([0, 10, 0]) rotate_extrude(angle = 90, $fn = 8)
	translate([-3, 0]) square([1, 1]);
