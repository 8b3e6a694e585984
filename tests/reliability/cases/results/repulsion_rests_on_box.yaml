# The neighbour that must not count: a ball at rest on a thick box in
# contact_mode: repulsion sinks a little into its top face and never leaves through the far side:
# no node tunnelled, the free run completes.
softplan: 1
world:
  bounds: {min: [-2, -3, -2], max: [2, 2, 2]}
  gravity: [0, -9.81, 0]
obstacles:
  - {type: box, name: block, center: [0, -0.5, 0], half_extents: [1.0, 0.5, 1.0]}
body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
  position: [0, 0.3, 0]
  stiffness: 500
simulation:
  contact_mode: repulsion
  repulsion_stiffness: 20000
  dt: auto
  max_time: 1.0
