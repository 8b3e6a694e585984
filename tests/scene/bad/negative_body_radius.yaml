softplan: 1
body:
  mesh: {type: icosphere, radius: -0.5}
