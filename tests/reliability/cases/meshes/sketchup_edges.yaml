softplan: 1
obstacles:
  - {type: mesh, path: sketchup_box_edges.dae}
