softplan: 1
obstacles:
  - {type: mesh, path: node_cycle.gltf}
