softplan: 1
world:
  bounds: {min: [-1, 1, -1], max: [1, -1, 1]}
