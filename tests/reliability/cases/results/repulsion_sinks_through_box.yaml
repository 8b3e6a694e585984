# `contact_mode: repulsion` (a penalty force, no swept contacts) lets a heavy ball
# (30 kg) sink through a 2 cm box over several steps: each node ends a step inside the box and leaves
# through its underside in a later one. No single step carries a node from above the box to
# below it, so only the multi-step test of the monitor can see it. The free run must end
# `tunnelled` (exit 8), never `completed`.
softplan: 1
world:
  bounds: {min: [-2, -3, -2], max: [2, 2, 2]}
  gravity: [0, -9.81, 0]
obstacles:
  - {type: box, name: thin_box, center: [0, 0, 0], half_extents: [1.0, 0.01, 1.0]}
body:
  mesh: {type: icosphere, level: 3, radius: 0.25}
  position: [0, 0.6, 0]
  velocity: [0, 0, 0]
  mass: 30
  stiffness: 2000
simulation:
  contact_mode: repulsion
  dt: auto
  max_time: 2.0
