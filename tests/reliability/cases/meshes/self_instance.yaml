softplan: 1
obstacles:
  - {type: mesh, path: self_instance.dae}
