softplan: 1
obstacles:
  - {type: plane, normal: [0, 1, 0], offset: 0, motion: {type: linear, velocity: [0, 1, 0]}}
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
  position: [0, 1, 0]
