softplan: 1
obstacles:
  - type: mesh
    name: open_crate
    sides: solid
    path: meshes/open_box.obj
