softplan: 1
# A box 0.6 x 0.6 x 0.3 m cannot hold a ball 0.5 m across in any turn.
body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
task:
  start: [-1, 0, 0]
  goal_region: {type: box, center: [1, 0, 0], half_extents: [0.3, 0.3, 0.15]}
