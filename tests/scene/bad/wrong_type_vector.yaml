softplan: 1
world:
  gravity: -9.81
