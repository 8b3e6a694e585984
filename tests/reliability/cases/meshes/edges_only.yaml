softplan: 1
obstacles:
  - {type: mesh, path: edges_only.dae}
