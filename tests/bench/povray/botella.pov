// botella.pov - POV-Ray 3.7 version of scenes/paper/botella.scn (the
// paper's "botella": a hollow bottle with a punt, a quarter of it cut
// away), for the peer benchmark.  Same geometry in the same
// (right-handed, z up) coordinates, the same camera rays and the same
// one-level ambient + Lambert shading as vecino; see README.md for the
// mapping.
//
//   povray +Ibotella.pov +Obotella.png +W640 +H480 -D -A [Declare=SHADOWS=0]
#version 3.7;

// SHADOWS=1 (the default here) casts shadows as `vecino --shadows` does;
// Declare=SHADOWS=0 on the command line makes every light shadowless,
// which is what the .scn asks for (vecino's default).
#ifndef (SHADOWS) #declare SHADOWS = 1; #end

// ambient 0.1 (the scene default); every colour is linear RGB
global_settings { assumed_gamma 1.0  ambient_light rgb <0.1, 0.1, 0.1> }
background { color rgb <0.93, 0.9, 0.82> }

// camera { eye 8 -10.5 9  target 0 0 2.6  up 0 0 1  fov 27 }
#declare Eye    = <8, -10.5, 9>;
#declare Target = <0, 0, 2.6>;
#declare Up     = <0, 0, 1>;
#declare Fov    = 27;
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

light_source { <-5, -9, 10>  color rgb <1, 1, 1>
  #if (!SHADOWS) shadowless #end }
light_source { <-9, -6, 4>  color rgb <0.35, 0.35, 0.4>
  #if (!SHADOWS) shadowless #end }

// color 0.12 0.42 0.22 (ambient 1, diffuse 1)
#declare Paint = texture {
  pigment { color rgb <0.12, 0.42, 0.22> }
  finish { ambient 1  diffuse 1  specular 0  phong 0 }
}

#declare Outside = difference {
  union {
    cylinder { <0, 0, 0>,   <0, 0, 3>,   1 }
    cone     { <0, 0, 3>,   1, <0, 0, 4>, 0.36 }
    cylinder { <0, 0, 3.9>, <0, 0, 5.2>, 0.36 }
    intersection {
      sphere { <0, 0, 5.2>, 0.46 }
      plane  { <0, 0,  1>,  5.42 }
      plane  { <0, 0, -1>, -5.02 }
    }
  }
  sphere { <0, 0, -0.45>, 0.72 }
}

// POV-Ray shows the disc z = 3 where the cylinder's top cap meets the
// cone's base cap exactly (a coincident-surface artefact that vecino does
// not have), so the cone starts 0.001 lower here, on the same slope: it
// still has radius 0.9 at z = 3, and the shape differs by under 0.001.
#declare Inside = union {
  cylinder { <0, 0, 0.45>, <0, 0, 3>,    0.9 }
  cone     { <0, 0, 3 - 0.001>, 0.9 + 0.001 * 0.65 / 0.95, <0, 0, 3.95>, 0.25 }
  cylinder { <0, 0, 3.85>, <0, 0, 5.7>,  0.25 }
}

difference {
  object { Outside }
  object { Inside }
  box { <0, -1.5, -0.5>, <1.5, 0, 6> }
  rotate <0, 0, -20>
  texture { Paint }
}
