# no_path: a solid wall spans the whole world between start and goal, so no route exists.
# Demonstrates the planner's failure report: `softplan run` must exit with code 3 (no safe path)
# instead of searching forever or pushing the body through the wall.
softplan: 1

world:
  bounds: {min: [-2.0, -1.0, -1.0], max: [2.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  - type: box
    name: wall
    center: [0.0, 0.0, 0.0]
    half_extents: [0.1, 1.5, 1.5]   # reaches past every side of the world bounds

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}
  mass: 0.5
  stiffness: 500.0
  gas_amount: 5.0

task:
  start: [-1.2, 0.0, 0.0]
  goal: [1.2, 0.0, 0.0]

planner:
  type: prm
  clearance: 0.1
  max_milestones: 2000

simulation:
  # auto: 0.7 of the stable step estimated from the body (9.28e-4 s), i.e. 6.5e-4 s; bisection
  # finds it stable up to 9.4e-4 s (tests/sim/stable_step_test.cpp).
  dt: auto
  max_time: 10.0
