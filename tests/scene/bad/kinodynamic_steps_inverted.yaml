softplan: 1
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
task:
  start: [-1, 0, 0]
  goal: [1, 0, 0]
planner:
  type: sst
  kinodynamic: {min_steps: 4, max_steps: 2, max_propagtions: 10}
