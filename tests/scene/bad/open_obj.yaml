softplan: 1
body:
  mesh: {type: obj, path: meshes/open_box.obj}
