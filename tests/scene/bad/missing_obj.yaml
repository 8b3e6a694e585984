softplan: 1
body:
  mesh:
    type: obj
    path: meshes/does_not_exist.obj
