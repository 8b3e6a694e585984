softplan: 1
obstacles:
  - type: box
    center: [0, 0, 0]
    half_extents: [1, -0.5, 1]
