# jumble: a cluttered room of boxes, spheres and one mesh obstacle (a torus loaded from
# meshes/torus.obj, its hole facing the direction of travel). The ball crosses from one end to
# the other. Demonstrates mixed obstacle types, rotated boxes, the triangle grid for mesh
# obstacles, and a planner path with many turns. No gravity.
softplan: 1

world:
  bounds: {min: [-3.0, -1.5, -2.0], max: [3.0, 1.5, 2.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  - {type: mesh, name: torus, path: meshes/torus.obj, translation: [0.0, 0.0, 0.0],
     rotation_deg: [0, 0, 90], scale: 1.0}
  - {type: box, name: crate_a, center: [-1.5, -0.8, -1.0], half_extents: [0.3, 0.4, 0.3],
     rotation_deg: [0, 30, 0]}
  - {type: box, name: crate_b, center: [-1.2, 0.6, 1.1], half_extents: [0.25, 0.25, 0.5],
     rotation_deg: [0, 0, 20]}
  - {type: box, name: pillar_a, center: [-0.8, 0.0, -1.4], half_extents: [0.1, 1.5, 0.1]}
  - {type: sphere, name: boulder_a, center: [-1.4, 0.2, 0.2], radius: 0.35}
  - {type: sphere, name: boulder_b, center: [0.9, -0.7, 0.8], radius: 0.4}
  - {type: sphere, name: boulder_c, center: [1.3, 0.7, -0.6], radius: 0.3}
  - {type: box, name: shelf, center: [0.8, 0.9, 0.6], half_extents: [0.5, 0.1, 0.6]}
  - {type: box, name: crate_c, center: [1.6, -0.5, -0.4], half_extents: [0.3, 0.3, 0.3],
     rotation_deg: [15, 25, 0]}
  - {type: sphere, name: pebble_a, center: [-0.5, -1.0, 0.9], radius: 0.25}
  - {type: sphere, name: pebble_b, center: [0.4, 1.0, -1.2], radius: 0.25}
  - {type: box, name: pillar_b, center: [1.0, 0.0, 1.6], half_extents: [0.1, 1.5, 0.1]}
  - {type: box, name: crate_d, center: [-0.6, 1.0, 0.5], half_extents: [0.15, 0.15, 0.15],
     friction: 0.8}

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0

task:
  start: [-2.4, 0.0, 0.0]
  goal: [2.4, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.1
  initial_milestones: 800

follower:
  type: hybrid
  speed: 0.5

simulation:
  # auto: 0.7 of the stable step estimated from the body (9.28e-4 s), i.e. 6.5e-4 s; bisection
  # finds it stable up to 9.4e-4 s (tests/sim/stable_step_test.cpp).
  dt: auto
  max_time: 40.0
