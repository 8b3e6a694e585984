softplan: 1
simulation:
  max_time: 1e300
