# The same throw at a sphere as large as the ball (a sphere much smaller than the ball's
# edges, ~5 cm, slips between its nodes on either backend).
softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
  gravity: [0, 0, 0]
obstacles:
  - {type: sphere, name: ball, center: [0.17, 0, 0], radius: 0.17}
body:
  mesh: {type: icosphere, level: 2, radius: 0.17}
  position: [-0.5, 0, 0]
  velocity: [50, 0, 0]
  stiffness: 100
simulation:
  backend: bullet
  dt: 1.6666666666666667e-3
  max_time: 0.05
  max_speed: 1000
