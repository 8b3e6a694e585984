softplan: 1
obstacles:
  - {type: sphere, name: boulder, center: [-1, 0, 0], radius: 0.5}
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
task:
  start: [-1, 0.1, 0]
  goal: [1, 0, 0]
