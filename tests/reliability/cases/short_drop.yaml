# A short, stable drop and nothing else: a free run (no task) that ends `ok` in a fraction of a
# second. The cases give it flags that do nothing without a task or without --frames (each must
# say so on stderr, and the run still succeeds), and replay frame_logs/ through it.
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
  fps: 20
