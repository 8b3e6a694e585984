softplan: 1
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
task:
  start: [-1, 0, 0]
  goal_region: {type: box, center: [1, 0, 0], half_extents: [0.5, 0.5, 0.5], radius: 0.3}
