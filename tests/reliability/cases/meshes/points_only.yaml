softplan: 1
obstacles:
  - {type: mesh, path: points_only.gltf}
