softplan: 1
world:
  gravity: [0, -.inf, 0]
