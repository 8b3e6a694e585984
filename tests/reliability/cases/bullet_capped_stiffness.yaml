# A stiffness Bullet's position-based links cannot reach at this dt (more than 64 iterations):
# the run goes on with a softer body and says so in a warning; `--strict` refuses to start it.
softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1, 1]}
  gravity: [0, 0, 0]
body:
  mesh: {type: icosphere, level: 1, radius: 0.2}
  stiffness: 1.0e+9
  gas_amount: 1.0
simulation:
  dt: 1.0e-3
  max_time: 0.01
