softplan: 1
simulation:
  dt: 1e-9
  max_time: 10000
