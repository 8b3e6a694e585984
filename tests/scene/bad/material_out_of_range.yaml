softplan: 1
body:
  mesh: {type: tet_box, size: [0.3, 0.3, 0.3], resolution: 2}
  material:
    model: rubber
    youngs_modulus: .inf
    poisson_ratio: 0.5
    density: 0
    damping: -0.1
    colour: red
