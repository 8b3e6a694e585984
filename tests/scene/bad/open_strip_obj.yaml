softplan: 1
body:
  mesh: {type: obj, path: meshes/open_strip.obj}
