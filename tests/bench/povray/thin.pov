// thin.pov - POV-Ray 3.7 version of tests/bench/aa/thin.scn, the
// thin-feature scene of the anti-aliasing bench; camera, lights and
// one-level shading written as for the paper's objects (README.md).
//
//   povray +Ithin.pov +Othin.png +W1920 +H1080 -D +A0.1 +AM2 +R3 Declare=SHADOWS=0
#version 3.7;

#ifndef (SHADOWS) #declare SHADOWS = 1; #end

global_settings { assumed_gamma 1.0  ambient_light rgb <0.1, 0.1, 0.1> }
background { color rgb <0.15, 0.19, 0.28> }

// camera { eye 0 -12 4  target 0 0 1.5  up 0 0 1  fov 35 }
#declare Eye    = <0, -12, 4>;
#declare Target = <0, 0, 1.5>;
#declare Up     = <0, 0, 1>;
#declare Fov    = 35;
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

light_source { <6, -8, 10>  color rgb <1, 1, 1>
  #if (!SHADOWS) shadowless #end }
light_source { <-8, -6, 4>  color rgb <0.3, 0.3, 0.35>
  #if (!SHADOWS) shadowless #end }

#macro Paint(R, G, B)
  texture { pigment { color rgb <R, G, B> }
            finish { ambient 1  diffuse 1  specular 0  phong 0 } }
#end

plane { <0, 0, 1>, 0  Paint(0.6, 0.6, 0.55) }

union {
  cylinder { <-3, 0, 0>, <-3, 0, 3>, 0.0008 }
  cylinder { <-2.2, 0, 0>, <-2.2, 0, 3>, 0.0015 }
  cylinder { <-1.4, 0, 0>, <-1.4, 0, 3>, 0.003 }
  cylinder { <-0.6, 0, 0>, <-0.6, 0, 3>, 0.006 }
  cylinder { <0.25, 0, 0>, <0.25, 0, 3>, 0.0011 }
  cylinder { <1.1, 0, 0>, <1.1, 0, 3>, 0.0022 }
  cylinder { <1.9, 0, 0>, <1.9, 0, 3>, 0.0045 }
  cylinder { <2.7, 0, 0>, <2.7, 0, 3>, 0.0009 }
  Paint(0.8, 0.35, 0.1)
}

union {
  cylinder { <-3.6, 0.3, 0>, <-3.6, 0.3, 3.1>, 0.03 }
  cylinder { <3.6, 0.3, 0>, <3.6, 0.3, 3.1>, 0.03 }
  cylinder { <-3.6, 0.3, 2.55>, <3.6, 0.3, 2.55>, 0.0012 }
  cylinder { <-3.6, 0.3, 2.75>, <3.6, 0.3, 2.75>, 0.0025 }
  cylinder { <-3.6, 0.3, 2.95>, <3.6, 0.3, 2.95>, 0.005 }
  Paint(0.2, 0.2, 0.22)
}

difference {
  box { <-1.1, 1, 0>, <1.1, 1.1, 1.3> }
  box { <-0.851, 0.9, 0.2>, <-0.849, 1.2, 1.1> }
  box { <-0.552, 0.9, 0.2>, <-0.548, 1.2, 1.1> }
  box { <-0.254, 0.9, 0.2>, <-0.246, 1.2, 1.1> }
  box { <0.042, 0.9, 0.2>, <0.058, 1.2, 1.1> }
  box { <0.3485, 0.9, 0.2>, <0.3515, 1.2, 1.1> }
  box { <0.647, 0.9, 0.2>, <0.653, 1.2, 1.1> }
  Paint(0.85, 0.85, 0.8)
}
