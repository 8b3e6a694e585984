softplan: 1
body:
  mesh: {type: obj, path: meshes/bad_index.obj}
