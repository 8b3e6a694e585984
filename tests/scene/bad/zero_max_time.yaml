softplan: 1
simulation:
  max_time: 0.0
