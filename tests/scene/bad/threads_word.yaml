softplan: 1
simulation:
  threads: lots
