# 10^8 milestones: the roadmap alone would need about 140 GB; refused up front with the estimate.
softplan: 1
world: {bounds: {min: [-1, -1, -1], max: [1, 1, 1]}, gravity: [0, 0, 0]}
body: {mesh: {type: icosphere, level: 1, radius: 0.1}, mass: 0.2}
task: {start: [-0.6, 0, 0], goal: [0.6, 0, 0]}
planner: {initial_milestones: 100000000, max_milestones: 100000000}
