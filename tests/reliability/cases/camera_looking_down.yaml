# The camera looks straight down, along the scene's up direction (against gravity): a top-down
# view, allowed (the renderer picks the picture's up).
softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1.5, 1]}
obstacles:
  - {type: plane, name: ground, normal: [0, 1, 0], offset: 0}
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
  position: [0, 0.6, 0]
  stiffness: 100
simulation:
  dt: 0.002
  max_time: 0.05
render:
  width: 32
  height: 24
  camera: {position: [0, 3, 0], target: [0, 0.5, 0]}
