softplan: 1
body:
  mesh: {type: icosphere, radii: [0.5, 0.4, 0.3]}
