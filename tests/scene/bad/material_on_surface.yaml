softplan: 1
body:
  mesh: {type: icosphere, level: 2, radius: 0.2}
  material: {youngs_modulus: 3.0e4}
