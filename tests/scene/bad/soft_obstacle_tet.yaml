softplan: 1
world:
  bounds: {min: [-2.0, -1.0, -1.0], max: [2.0, 1.0, 1.0]}
soft_obstacles:
  - {name: jelly, position: [1.0, 0, 0], mesh: {type: tet_ball, radius: 0.2}}
