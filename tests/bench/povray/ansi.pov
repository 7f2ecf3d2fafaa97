// ansi.pov - POV-Ray 3.7 version of scenes/paper/ansi.scn (the paper's
// "ansi" object: a flange with a hub, four gusset ribs, a keyed bore,
// four bolt holes, two flats and two rim notches), for the peer
// benchmark.  Same geometry in the same (right-handed, z up) coordinates,
// the same camera rays and the same one-level ambient + Lambert shading
// as vecino; see README.md for the mapping.
//
//   povray +Iansi.pov +Oansi.png +W640 +H480 -D -A [Declare=SHADOWS=0]
#version 3.7;

// SHADOWS=1 (the default here) casts shadows as `vecino --shadows` does;
// Declare=SHADOWS=0 on the command line makes every light shadowless,
// which is what the .scn asks for (vecino's default).
#ifndef (SHADOWS) #declare SHADOWS = 1; #end

// ambient 0.1 (the scene default); every colour is linear RGB
global_settings { assumed_gamma 1.0  ambient_light rgb <0.1, 0.1, 0.1> }
background { color rgb <0.15, 0.19, 0.28> }

// camera { eye 7.2 -9.5 8.4  target 0 0 0.85  up 0 0 1  fov 28 }
#declare Eye    = <7.2, -9.5, 8.4>;
#declare Target = <0, 0, 0.85>;
#declare Up     = <0, 0, 1>;
#declare Fov    = 28;
#declare CW = vnormalize(Target - Eye);
#declare CU = vnormalize(vcross(CW, Up));
#declare CV = vcross(CU, CW);
#declare CH = tan(radians(Fov / 2));
camera {
  perspective
  location  Eye
  direction CW
  right     CU * (2 * CH * image_width / image_height)
  up        CV * (2 * CH)
}

light_source { <9, -6, 14>  color rgb <1, 1, 1>
  #if (!SHADOWS) shadowless #end }
light_source { <-10, -7, 5>  color rgb <0.35, 0.35, 0.4>
  #if (!SHADOWS) shadowless #end }

// color 0.72 0.5 0.28 (ambient 1, diffuse 1)
#declare Paint = texture {
  pigment { color rgb <0.72, 0.5, 0.28> }
  finish { ambient 1  diffuse 1  specular 0  phong 0 }
}

#declare Plate = intersection {
  cylinder { <0, 0, 0>, <0, 0, 0.6>, 3 }
  plane { <0,  1, 0>, 2.55 }
  plane { <0, -1, 0>, 2.55 }
}

// vecino's plane { normal 1.6 0 1.1  offset 4.42 } is n.p <= 4.42; POV-Ray
// normalizes the normal and keeps the distance, so divide by |n|.
#declare Rib = intersection {
  box { <0.9, -0.16, 0.3>, <2.35, 0.16, 2.2> }
  plane { <1.6, 0, 1.1>, 4.42 / vlength(<1.6, 0, 1.1>) }
}

#declare Bolt = cylinder { <1.5556, 1.5556, -0.5>, <1.5556, 1.5556, 1.1>, 0.3 }

#declare Notch = box { <2.65, -0.32, -0.5>, <3.5, 0.32, 1.1> }

difference {
  union {
    object { Plate }
    cylinder { <0, 0, 0.3>, <0, 0, 2.6>, 1.25 }
    object { Rib }
    object { Rib rotate <0, 0, 90> }
    object { Rib rotate <0, 0, 180> }
    object { Rib rotate <0, 0, 270> }
  }
  cylinder { <0, 0, -0.5>, <0, 0, 3.1>, 0.7 }
  box { <0.5, -0.25, -0.5>, <0.98, 0.25, 3.1> rotate <0, 0, 100> }
  object { Bolt }
  object { Bolt rotate <0, 0, 90> }
  object { Bolt rotate <0, 0, 180> }
  object { Bolt rotate <0, 0, 270> }
  object { Notch }
  object { Notch rotate <0, 0, 180> }
  rotate <0, 0, -12>
  texture { Paint }
}
