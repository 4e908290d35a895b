xof 0303txt 0032
template Vector {
 <3d82ab5e-62da-11cf-ab39-0020af71e433>
 FLOAT x;
 FLOAT y;
 FLOAT z;
}
// a comment
# another one, with { and }
Frame Root {
 FrameTransformMatrix {
  1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;;
 }
 Mesh quad {
  4;
  0.0;0.0;0.0;,
  1.0;0.0;0.0;,
  1.0;1.0;0.0;,
  0.0;1.0;0.0;;
  2;
  3;0,1,2;,
  3;0,2,3;;
  MeshNormals {
   1;
   0.0;0.0;1.0;;
   2;
   3;0,0,0;,
   3;0,0,0;;
  }
  MeshTextureCoords {
   4;
   0.0;0.0;,
   1.0;0.0;,
   1.0;1.0;,
   0.0;1.0;;
  }
  SkinWeights {
   "Root";
   3;
   0,
   1,
   2;
   1.0,
   0.5,
   0.25;
   1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;;
  }
 }
}
AnimTicksPerSecond {
 4800;
}
AnimationSet walk {
 Animation {
  { Root }
  AnimationKey rot {
   0;
   2;
   0;4;1.0,0.0,0.0,0.0;;,
   160;4;0.707107,0.707107,0.0,0.0;;;
  }
 }
}
