softplan: 1
body:
  mesh: {type: file, path: meshes/bowtie_tetrahedra.obj}
