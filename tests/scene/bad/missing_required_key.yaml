softplan: 1
obstacles:
  - type: box
    name: crate
    center: [0, 0, 0]
