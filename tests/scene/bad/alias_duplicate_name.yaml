softplan: 1
obstacles:
  - &rock {type: mesh, name: rock, path: meshes/tetrahedron.obj}
  - *rock
