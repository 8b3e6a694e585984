softplan: 1
obstacles:
  - type: mesh
    path: meshes/nan_vertex.obj
