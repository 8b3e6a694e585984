softplan: 1
body:
  mesh: {type: tet_ball, radius: 0, level: 7}
  material: {youngs_modulus: 3.0e4}
