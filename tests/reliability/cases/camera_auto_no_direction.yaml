# Automatic framing looks along target - position, which is zero here: there is no direction to
# frame the world bounds from. `--frames` must refuse it (render.camera, exit 2).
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
  camera: {automatic: true, position: [0.5, 0.5, 0.5], target: [0.5, 0.5, 0.5]}
