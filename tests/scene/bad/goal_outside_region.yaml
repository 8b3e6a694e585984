softplan: 1
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
task:
  start: [-1, 0, 0]
  goal: [2, 0, 0]
  goal_tolerance: 0.2
  goal_region: {type: sphere, center: [1, 0, 0], radius: 0.5}
