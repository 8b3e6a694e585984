softplan: 1
obstacles:
  - type: mesh
    path: meshes
