softplan: 1
simulation:
  dt: -0.001
