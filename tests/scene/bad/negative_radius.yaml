softplan: 1
obstacles:
  - type: sphere
    center: [0, 0, 0]
    radius: -1
