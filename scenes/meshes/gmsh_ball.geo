// A ball of radius 0.25 m as a soft body made of tetrahedra (470 nodes, 1812 tets), made with
// Gmsh 4.8.4 (Debian 12: apt-get install gmsh):
//   gmsh -3 gmsh_ball.geo -format msh4 -o gmsh_ball.msh
SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, 0.25};
Mesh.CharacteristicLengthMax = 0.06;
