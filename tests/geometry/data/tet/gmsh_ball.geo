// A ball of radius 0.25 m for the tet reader tests (coarse: a few hundred tets).
// gmsh -3 gmsh_ball.geo -format msh4 -o gmsh_ball.msh        (and -bin, -format vtk)
SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, 0.25};
Mesh.CharacteristicLengthMax = 0.1;
