softplan: 1
body:
  mesh: {type: obj, path: meshes/nonmanifold.obj}
