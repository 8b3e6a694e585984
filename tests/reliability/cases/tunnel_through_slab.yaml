# The tunnelling probe on the native backend with its swept contacts off: a ball thrown at
# 50 m/s (dt 1/600 s: 8 cm a step) through a 2 cm slab. Every node passes through; the free run
# must not end `completed` but `tunnelled` (exit 8), with tunnelled_nodes in the report.
softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
  gravity: [0, 0, 0]
obstacles:
  - {type: box, name: slab, center: [0, 0, 0], half_extents: [0.01, 0.5, 0.5]}
body:
  mesh: {type: icosphere, level: 2, radius: 0.17}
  position: [-0.5, 0, 0]
  velocity: [50, 0, 0]
  stiffness: 100
simulation:
  dt: 1.6666666666666667e-3
  max_time: 0.05
  max_speed: 1000
  continuous_contacts: false
