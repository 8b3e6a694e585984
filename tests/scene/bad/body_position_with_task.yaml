softplan: 1
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
  position: [0, 0, 0]
task:
  start: [-1, 0, 0]
  goal: [1, 0, 0]
