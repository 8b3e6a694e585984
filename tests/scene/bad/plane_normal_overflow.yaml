softplan: 1
# The norm of this normal overflows (1.4e308 * 1.4e308): it must still become [0.7071, 0.7071, 0],
# and the goal below the plane x + y = 0 is then inside the solid half-space.
world:
  bounds: {min: [-3, -3, -3], max: [3, 3, 3]}
obstacles:
  - {type: plane, name: slope, normal: [1e308, 1e308, 0], offset: 0}
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
task:
  start: [1, 1, 0]
  goal: [-1, -1, 0]
