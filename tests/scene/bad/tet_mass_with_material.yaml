softplan: 1
body:
  mesh: {type: tet_box, size: [0.3, 0.3, 0.3], resolution: 2}
  material: {youngs_modulus: 3.0e4, poisson_ratio: 0.45, density: 1000}
  mass: 2.0
