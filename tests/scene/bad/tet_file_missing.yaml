softplan: 1
body:
  mesh: {type: tet_file, path: no_such_mesh.msh, scale: 0}
  material: {youngs_modulus: 3.0e4}
