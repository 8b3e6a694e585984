softplan: 1
obstacles:
  - {type: mesh, path: chunk_claims_4g.glb}
