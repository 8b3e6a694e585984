softplan: 1
body:
  mesh: {type: file, path: /dev/zero}
