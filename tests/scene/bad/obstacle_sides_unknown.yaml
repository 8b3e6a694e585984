softplan: 1
obstacles:
  - type: mesh
    sides: sideways
    path: meshes/open_box.obj
