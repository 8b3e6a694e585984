softplan: 1
obstacles:
  - {type: mesh, path: meshes/word_coordinate.off}
  - {type: mesh, path: meshes/index_out_of_range.off}
  - {type: mesh, path: meshes/nul_in_counts.off}
