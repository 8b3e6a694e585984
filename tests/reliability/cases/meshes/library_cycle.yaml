softplan: 1
obstacles:
  - {type: mesh, path: library_cycle.dae}
