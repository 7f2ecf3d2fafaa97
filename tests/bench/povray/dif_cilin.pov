// dif_cilin.pov - POV-Ray 3.7 version of scenes/paper/dif_cilin.scn (the
// paper's "dif_cilin": a capsule minus a thinner capsule, one end sliced
// off and a quarter cut away), for the peer benchmark.  Same geometry in
// the same (right-handed, z up) coordinates, the same camera rays and the
// same one-level ambient + Lambert shading as vecino; see README.md for
// the mapping.
//
//   povray +Idif_cilin.pov +Odif_cilin.png +W640 +H480 -D -A \
//          [Declare=SHADOWS=0]
#version 3.7;

// SHADOWS=1 (the default here) casts shadows as `vecino --shadows` does;
// Declare=SHADOWS=0 on the command line makes every light shadowless,
// which is what the .scn asks for (vecino's default).
#ifndef (SHADOWS) #declare SHADOWS = 1; #end

// ambient 0.1 (the scene default); every colour is linear RGB
global_settings { assumed_gamma 1.0  ambient_light rgb <0.1, 0.1, 0.1> }
background { color rgb <0.16, 0.17, 0.22> }

// camera { eye 5.5 -8 5.5  target 0 0 0  up 0 0 1  fov 32 }
#declare Eye    = <5.5, -8, 5.5>;
#declare Target = <0, 0, 0>;
#declare Up     = <0, 0, 1>;
#declare Fov    = 32;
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

light_source { <9, -2, 9>  color rgb <1, 1, 1>
  #if (!SHADOWS) shadowless #end }
light_source { <-9, -5, 3>  color rgb <0.35, 0.35, 0.4>
  #if (!SHADOWS) shadowless #end }

// color 0.85 0.35 0.2 (ambient 1, diffuse 1)
#declare Paint = texture {
  pigment { color rgb <0.85, 0.35, 0.2> }
  finish { ambient 1  diffuse 1  specular 0  phong 0 }
}

#declare Outer = union {
  cylinder { <-2, 0, 0>, <2, 0, 0>, 1 }
  sphere { <-2, 0, 0>, 1 }
  sphere { < 2, 0, 0>, 1 }
}

#declare Inner = union {
  cylinder { <-2, 0, 0>, <2, 0, 0>, 0.8 }
  sphere { <-2, 0, 0>, 0.8 }
  sphere { < 2, 0, 0>, 0.8 }
}

#declare Window = intersection {
  plane { <1,  0,  0>, 1 }
  plane { <0, -1,  0>, 0 }
  plane { <0,  0, -1>, 0 }
}

difference {
  intersection {
    difference { object { Outer } object { Inner } }
    plane { <-1, 0, 0>, 2.45 }
  }
  object { Window }
  rotate <0, 0, 165>
  texture { Paint }
}
