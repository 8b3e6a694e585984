softplan: 1
body:
  mesh: {type: icosphere, level: 1, radius: 0.5}
  stiffnes: 100
