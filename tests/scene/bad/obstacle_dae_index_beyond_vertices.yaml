softplan: 1
obstacles:
  - type: mesh
    path: meshes/index_beyond_vertices.dae
