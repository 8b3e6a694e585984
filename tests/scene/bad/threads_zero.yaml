softplan: 1
simulation:
  threads: 0
