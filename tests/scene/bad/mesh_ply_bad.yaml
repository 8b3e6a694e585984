softplan: 1
obstacles:
  - {type: mesh, path: meshes/inf_coordinate.ply}
  - {type: mesh, path: meshes/index_wraps.ply}
  - {type: mesh, path: meshes/fractional_index.ply}
