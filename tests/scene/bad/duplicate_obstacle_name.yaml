softplan: 1
obstacles:
  - {type: sphere, name: rock, center: [0, 0, 0], radius: 0.5}
  - {type: sphere, name: rock, center: [2, 0, 0], radius: 0.5}
