softplan: 1
obstacles:
  - {type: mesh, path: count_claims_100m.stl}
