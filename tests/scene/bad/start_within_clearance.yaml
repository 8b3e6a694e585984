softplan: 1
world: {bounds: {min: [-1, -1, -1], max: [1, 1, 1]}, gravity: [0, 0, 0]}
obstacles:
  - {type: box, name: wall, center: [0, 0, 0], half_extents: [0.05, 0.5, 0.5]}
body: {mesh: {type: icosphere, level: 1, radius: 0.02}, mass: 0.2}
task:
  start: [-0.12, 0, 0]
  goal: [0.6, 0, 0]
planner: {clearance: 0.1}
