softplan: 1
obstacles:
  - {type: mesh, path: meshes/nan_vertex.stl}
  - {type: mesh, path: meshes/facet_four_vertices.stl}
  - {type: mesh, path: meshes/indented_word.stl}
  - {type: mesh, path: meshes/nan_binary.stl}
