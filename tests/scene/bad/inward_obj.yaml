# Valid: an inward-wound closed mesh is flipped outward, with a notice.
softplan: 1
body:
  mesh: {type: obj, path: meshes/inward_tetrahedron.obj}
