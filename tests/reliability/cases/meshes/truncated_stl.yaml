# The body itself is the hostile mesh.
softplan: 1
body:
  mesh: {type: file, path: truncated.stl}
