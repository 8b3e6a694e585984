softplan: 1
body:
  mesh: {type: file, path: meshes/open_box.stl}
