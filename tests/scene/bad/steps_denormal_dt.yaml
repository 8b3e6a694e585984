softplan: 1
simulation:
  dt: 5e-324
