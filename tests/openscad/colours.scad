color("red") translate([0,0,-20]) linear_extrude(height=2,center=true) difference(){ square(30,center=true); circle(10);}
color("green") rotate([0,90,0]) translate([0,0,-20]) linear_extrude(height=2,center=true) difference(){ square(30,center=true); square(20,center=true);}
color("cyan") rotate([-90,0,0]) translate([0,0,20]) linear_extrude(height=2,center=true) difference(){ square(30,center=true); circle(8,$fn=3);}
color("yellow") translate([0,0,20]) linear_extrude(height=2,center=true) difference(){ square(30,center=true); circle(8);}
