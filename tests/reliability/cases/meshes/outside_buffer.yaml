softplan: 1
obstacles:
  - {type: mesh, path: outside_buffer.gltf}
