softplan: 1
simulaton:
  dt: 0.001
