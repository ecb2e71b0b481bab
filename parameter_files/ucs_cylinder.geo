// The cylindrical core of parameter_files/ucs_cylinder.prm: diameter 20 mm,
// length 40 mm along y (L/D = 2), tetrahedra of about `size' each split into
// four hexahedra (Gmsh's all-hexahedral subdivision), so that the grain
// boundaries face every direction and the curved surface is followed.
// Physical volume 0 is material 0; physical surfaces 1 (the curved side),
// 2 (y = 0) and 3 (y = 40 mm) are boundary ids.
//   gmsh -3 -format msh2 ucs_cylinder.geo -o ucs_cylinder.msh
//   (with -setnumber size 0.006 and -o ucs_cylinder_coarse.msh, the mesh
//   of the tests)
SetFactory("OpenCASCADE");
DefineConstant[size = 0.004];
radius = 0.01;
length = 0.04;
Cylinder(1) = {0, 0, 0, 0, length, 0, radius};
Physical Volume(0) = {1};
eps = 1e-6;
Physical Surface(2) = Surface In BoundingBox{-radius - eps, -eps, -radius - eps, radius + eps, eps, radius + eps};
Physical Surface(3) = Surface In BoundingBox{-radius - eps, length - eps, -radius - eps, radius + eps, length + eps, radius + eps};
// The curved side: every surface but the two ends.
side[] = Surface{:};
side[] -= {Surface In BoundingBox{-radius - eps, -eps, -radius - eps, radius + eps, eps, radius + eps}};
side[] -= {Surface In BoundingBox{-radius - eps, length - eps, -radius - eps, radius + eps, length + eps, radius + eps}};
Physical Surface(1) = {side[]};
Mesh.CharacteristicLengthMin = size;
Mesh.CharacteristicLengthMax = size;
Mesh.SubdivisionAlgorithm = 2;
Mesh.RandomSeed = 1;
