softplan: 1
body:
  mesh: {type: tet_box, size: [0.3, 0.3, 0.3], resolution: 2}
  material: {youngs_modulus: 3.0e4}
  stiffness: 500
  bending_stiffness: 10
  gas_amount: 5
  volume_method: exact
  pressure_distribution: thirds
  damping: 0.05
