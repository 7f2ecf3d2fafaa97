// decaucho.pov - POV-Ray 3.7 version of scenes/paper/decaucho.scn (the
// paper's "decaucho": a rubber mounting block with rounded edges, two
// bolt holes, a groove and a tunnel), for the peer benchmark.  Same
// geometry in the same (right-handed, z up) coordinates, the same camera
// rays and the same one-level ambient + Lambert shading as vecino; see
// README.md for the mapping.
//
//   povray +Idecaucho.pov +Odecaucho.png +W640 +H480 -D -A [Declare=SHADOWS=0]
#version 3.7;

// SHADOWS=1 (the default here) casts shadows as `vecino --shadows` does;
// Declare=SHADOWS=0 on the command line makes every light shadowless,
// which is what the .scn asks for (vecino's default).
#ifndef (SHADOWS) #declare SHADOWS = 1; #end

// ambient 0.1 (the scene default); every colour is linear RGB
global_settings { assumed_gamma 1.0  ambient_light rgb <0.1, 0.1, 0.1> }
background { color rgb <0.85, 0.8, 0.62> }

// camera { eye 6.5 -9 7  target 0 0 0.55  up 0 0 1  fov 25 }
#declare Eye    = <6.5, -9, 7>;
#declare Target = <0, 0, 0.55>;
#declare Up     = <0, 0, 1>;
#declare Fov    = 25;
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

light_source { <6, -8, 12>  color rgb <1, 1, 1>
  #if (!SHADOWS) shadowless #end }
light_source { <-9, -4, 5>  color rgb <0.35, 0.35, 0.4>
  #if (!SHADOWS) shadowless #end }

// color 0.14 0.14 0.15 (ambient 1, diffuse 1)
#declare Paint = texture {
  pigment { color rgb <0.14, 0.14, 0.15> }
  finish { ambient 1  diffuse 1  specular 0  phong 0 }
}

#declare Bar = union {
  box { <-2.2, -1, 0>,   <2.2, 1, 1> }
  box { <-2.2, -0.5, 0>, <2.2, 0.5, 1.5> }
  cylinder { <-2.2, -0.5, 1>, <2.2, -0.5, 1>, 0.5 }
  cylinder { <-2.2,  0.5, 1>, <2.2,  0.5, 1>, 0.5 }
}

difference {
  object { Bar }
  cylinder { <-1.45, 0, -0.5>, <-1.45, 0, 2>, 0.32 }
  cylinder { < 1.45, 0, -0.5>, < 1.45, 0, 2>, 0.32 }
  box { <-0.22, -1.5, 1.15>, <0.22, 1.5, 2> }
  box { <-0.6, -1.5, -0.5>,  <0.6, 1.5, 0.45> }
  rotate <0, 0, 10>
  texture { Paint }
}
