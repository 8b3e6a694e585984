softplan: 1
simulation:
  backend: physx
