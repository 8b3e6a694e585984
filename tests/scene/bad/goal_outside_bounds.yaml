softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
task:
  start: [-1, 0, 0]
  goal: [1, 5, 0]
