softplan: 1
obstacles:
  - {type: mesh, path: index_past_vertices.gltf}
