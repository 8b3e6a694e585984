# A stiffness Bullet's links cannot reach at this dt (more than 64 iterations: 1e6 N/m
# capped at 1.72e3 N/m) with much gas. Predicted from the requested stiffness the body would not
# inflate (V/V0 1.00, no warning: the old behaviour); from the reached one V/V0 2.90 (settled on
# Bullet, 4 s with this drag: 2.56). Both warnings are given; `--strict` refuses to start.
softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
  gravity: [0, 0, 0]
body:
  mesh: {type: icosphere, level: 2, radius: 0.2}
  stiffness: 1.0e+6
  gas_amount: 600
simulation:
  backend: bullet
  dt: 5.0e-3
  drag: 3.0
  max_time: 0.5
