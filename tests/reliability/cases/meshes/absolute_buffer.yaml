softplan: 1
obstacles:
  - {type: mesh, path: absolute_buffer.gltf}
