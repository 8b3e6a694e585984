# The camera is placed at the origin, and its target defaults to the origin too: no view
# direction. The scene loads (and runs without --frames); `softplan run --frames` and
# `softplan render` must refuse it (render.camera, exit 2) rather than draw a blank picture.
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
  camera: {position: [0, 0, 0]}
