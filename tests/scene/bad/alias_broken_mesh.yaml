softplan: 1
obstacles:
  - &rock {type: mesh, path: meshes/nan_vertex.obj}
  - *rock
  - *rock
