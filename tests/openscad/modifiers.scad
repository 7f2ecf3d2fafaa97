// The modifiers: '#' is part of the model, '%' and '*' are not; $fn and
// friends are ignored (vecino renders the true quadrics).
$fn = 12;
cube(2, center = true);
#translate([3, 0, 0]) sphere(1, $fn = 6);
%translate([0, 3, 0]) cylinder(h = 2, r = 1);
*translate([3, 3, 0]) cube(1);
translate([6, 0, 0]) difference() {
	cube(2, center = true);
	%sphere(1.3);             // not subtracted: the cube stays whole
	#cylinder(h = 3, r = 0.5, center = true, $fa = 1, $fs = 0.1);
	*sphere(1.2);
}
translate([9, 0, 0]) intersection() {
	%cube(0.5);               // not part of the intersection
	sphere(1);
}
