# narrow_gap: two horizontal slabs leave a 0.36 m slit in a wall that spans the world; the ball's
# rest diameter is 0.50 m, so it must squeeze through (flatten by ~28%) to reach the goal on the
# other side. Demonstrates planning with a point robot plus clearance, and a follower pushing a
# deformable body through a gap narrower than itself. No gravity.
softplan: 1

world:
  bounds: {min: [-2.0, -1.0, -1.0], max: [2.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  # The slabs reach past the world bounds so that the slit is the only way through.
  - type: box
    name: lower_slab
    center: [0.0, -0.69, 0.0]    # top face at y = -0.18
    half_extents: [0.1, 0.51, 1.2]
  - type: box
    name: upper_slab
    center: [0.0, 0.69, 0.0]     # bottom face at y = +0.18
    half_extents: [0.1, 0.51, 1.2]

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0

task:
  start: [-1.2, 0.0, 0.0]
  goal: [1.2, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.1   # the slit (0.36 m) admits the point robot with 0.1 m clearance

follower:
  type: hybrid
  speed: 0.5

simulation:
  # auto: 0.7 of the stable step estimated from the body (9.28e-4 s), i.e. 6.5e-4 s; bisection
  # finds it stable up to 9.4e-4 s (tests/sim/stable_step_test.cpp).
  dt: auto
  max_time: 20.0

constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5
