softplan: 1
obstacles:
  - type: plane
    normal: [0, 0, 0]
