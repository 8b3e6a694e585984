softplan: 1
obstacles:
  - type: box
    center: [2, 0, 0]
    half_extents: [0.1, 0.1, 0.1]
    motion: {type: keyframes, times: [0, 2, 1], offsets: [[0, 0, 0], [0, 1, 0]]}
  - type: box
    center: [-2, 0, 0]
    half_extents: [0.1, 0.1, 0.1]
    motion: {type: oscillate, amplitude: [0, 1, 0], period: 0, velocity: [1, 0, 0]}
body:
  mesh: {type: icosphere, level: 1, radius: 0.25}
  position: [0, 1, 0]
