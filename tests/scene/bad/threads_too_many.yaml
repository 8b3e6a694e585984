softplan: 1
simulation:
  threads: 1000
