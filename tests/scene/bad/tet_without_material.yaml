softplan: 1
body:
  mesh: {type: tet_ball, radius: 0.2, level: 1}
  friction: 0.3
