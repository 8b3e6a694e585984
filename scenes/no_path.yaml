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
  dt: 5.0e-4
  max_time: 10.0
