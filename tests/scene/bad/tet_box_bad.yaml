softplan: 1
body:
  mesh: {type: tet_box, size: [0.3, -0.3, 0.3], resolution: 65, radius: 1}
  material: {youngs_modulus: 3.0e4}
