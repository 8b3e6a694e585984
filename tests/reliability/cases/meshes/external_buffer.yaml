softplan: 1
obstacles:
  - {type: mesh, path: external_buffer.gltf}
