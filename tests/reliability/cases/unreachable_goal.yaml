# A goal unreachable by construction: a wall reaches past every side of the world bounds, so no
# roadmap of any size joins start and goal. The planner must give up when its milestone budget
# is spent (kept small here so that the case is quick) and `softplan run` must exit 7
# (roadmap_budget: start and goal never connected).
softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1, 1]}
  gravity: [0, 0, 0]
obstacles:
  - {type: box, name: wall, center: [0, 0, 0], half_extents: [0.05, 1.5, 1.5]}
body:
  mesh: {type: icosphere, level: 1, radius: 0.1}
  mass: 0.2
  stiffness: 200.0
  gas_amount: 1.0
task:
  start: [-0.6, 0, 0]
  goal: [0.6, 0, 0]
planner:
  clearance: 0.05
  initial_milestones: 50
  max_milestones: 200
simulation:
  dt: 1.0e-3
  max_time: 2.0
