softplan: 1
# A ball of radius 0.25 m cannot end wholly inside a sphere of radius 0.15 m.
body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
task:
  start: [-1, 0, 0]
  goal_region: {type: sphere, center: [1, 0, 0], radius: 0.15}
