softplan: 1
body: {mesh: {type: icosphere, level: 1, radius: 0.1}}
task: {start: [-0.5, 0, 0], goal: [0.5, 0, 0]}
planner:
  sampler: bridge
