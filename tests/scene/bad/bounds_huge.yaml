softplan: 1
world:
  bounds:
    min: [-1e308, -1, -1]
    max: [1e308, 1, 2e9]
