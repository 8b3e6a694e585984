# A camera 1e39 m away: finite, but beyond the single precision of the view matrix (every
# vertex would land at infinity). `--frames` must refuse it (render.camera, exit 2).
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
  camera: {position: [1.0e39, 0, 0], target: [0, 0, 0]}
