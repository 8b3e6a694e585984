softplan: 1
body:
  mesh: {type: ellipsoid, level: 1, radii: [0.4, 0.2, 0.2]}
task:
  start: [-1, 0, 0]
  goal: [1, 0, 0]
  goal_orientation: {body_axis: [0, 0, 0], direction: [0, 1, 0]}
