softplan: 1
obstacles:
  - {type: mesh, path: meshes/face_two_vertices.obj}
  - {type: mesh, path: meshes/index_beyond_2_31.obj}
  - {type: mesh, path: meshes/index_overflows.obj}
  - {type: mesh, path: meshes/texcoord_out_of_range.obj}
