softplan: 1
obstacles:
  - type: plane
    normal: [0, 1, 0]
    offset: 0
    point: [0, 1, 0]
