# The same throw at a plane (the half-space x > 0 is solid): no sub-steps (a plane has no
# thickness to cross), 8 cm a step into it.
softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
  gravity: [0, 0, 0]
obstacles:
  - {type: plane, name: wall, normal: [-1, 0, 0], offset: 0}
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
