softplan: 1
obstacles:
  - type: cylinder
    center: [0, 0, 0]
