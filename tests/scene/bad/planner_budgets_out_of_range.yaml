softplan: 1
body: {mesh: {type: icosphere, level: 1, radius: 0.1}}
task: {start: [-0.5, 0, 0], goal: [0.5, 0, 0]}
planner:
  passage_attempts: 0
  edge_attempts: -1
  max_seconds: -2
  rrt_range: .nan
  rrt_max_iterations: 0
  growth_step: 0
