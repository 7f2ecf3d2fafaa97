// empaque.pov - POV-Ray 3.7 version of scenes/paper/empaque.scn (the
// paper's "empaque": a four-cylinder head gasket with 22 round holes,
// four oil slots and a tab), for the peer benchmark.  Same geometry in
// the same (right-handed, z up) coordinates, the same camera rays and the
// same one-level ambient + Lambert shading as vecino; see README.md for
// the mapping.
//
//   povray +Iempaque.pov +Oempaque.png +W640 +H480 -D -A [Declare=SHADOWS=0]
#version 3.7;

// SHADOWS=1 (the default here) casts shadows as `vecino --shadows` does;
// Declare=SHADOWS=0 on the command line makes every light shadowless,
// which is what the .scn asks for (vecino's default).
#ifndef (SHADOWS) #declare SHADOWS = 1; #end

// ambient 0.1 (the scene default); every colour is linear RGB
global_settings { assumed_gamma 1.0  ambient_light rgb <0.1, 0.1, 0.1> }
background { color rgb <0.13, 0.15, 0.2> }

// camera { eye 6.5 -9 9  target 0 0 0  up 0 0 1  fov 33 }
#declare Eye    = <6.5, -9, 9>;
#declare Target = <0, 0, 0>;
#declare Up     = <0, 0, 1>;
#declare Fov    = 33;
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
light_source { <-10, -3, 6>  color rgb <0.35, 0.35, 0.4>
  #if (!SHADOWS) shadowless #end }

// color 0.72 0.45 0.26 (ambient 1, diffuse 1)
#declare Paint = texture {
  pigment { color rgb <0.72, 0.45, 0.26> }
  finish { ambient 1  diffuse 1  specular 0  phong 0 }
}

#declare Bore  = cylinder { <0, 0, -0.5>, <0, 0, 0.7>, 0.95 }
#declare Bolt  = cylinder { <0, 0, -0.5>, <0, 0, 0.7>, 0.15 }
#declare Water = cylinder { <0, 0, -0.5>, <0, 0, 0.7>, 0.11 }
#declare Slot  = box { <4.33, 0.3, -0.5>, <4.5, 1.15, 0.7> }

difference {
  union {
    box { <-4.75, -1.85, 0>, <4.75, 1.85, 0.15> }
    box { <-0.65, -2.45, 0>, <0.65, -1.8, 0.15> }
  }
  box { <-0.35, -2.25, -0.5>, <0.35, -2.02, 0.7> }
  object { Bore translate <-3.3, 0, 0> }
  object { Bore translate <-1.1, 0, 0> }
  object { Bore translate < 1.1, 0, 0> }
  object { Bore translate < 3.3, 0, 0> }
  object { Bolt translate <-4.35, -1.45, 0> }
  object { Bolt translate <-4.35, 1.45, 0> }
  object { Bolt translate <-2.2,  -1.45, 0> }
  object { Bolt translate <-2.2,  1.45, 0> }
  object { Bolt translate < 0,    -1.45, 0> }
  object { Bolt translate < 0,    1.45, 0> }
  object { Bolt translate < 2.2,  -1.45, 0> }
  object { Bolt translate < 2.2,  1.45, 0> }
  object { Bolt translate < 4.35, -1.45, 0> }
  object { Bolt translate < 4.35, 1.45, 0> }
  object { Water translate <-3.3, -1.35, 0> }
  object { Water translate <-3.3, 1.35, 0> }
  object { Water translate <-1.1, -1.35, 0> }
  object { Water translate <-1.1, 1.35, 0> }
  object { Water translate < 1.1, -1.35, 0> }
  object { Water translate < 1.1, 1.35, 0> }
  object { Water translate < 3.3, -1.35, 0> }
  object { Water translate < 3.3, 1.35, 0> }
  object { Slot }
  object { Slot scale <1, -1, 1> }
  object { Slot scale <-1, 1, 1> }
  object { Slot scale <-1, -1, 1> }
  rotate <0, 0, 18>
  texture { Paint }
}
