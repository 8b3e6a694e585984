softplan: 1
body:
  mesh: {type: icosphere, level: 2.5}
