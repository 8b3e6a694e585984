softplan: 1
body:
  mesh: {type: obj, path: meshes/degenerate.obj}
