, 0.6, 2.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  - type: box
    name: wall_low           # z from -2.5 to -0.1
    center: [0.0, 0.0, -1.3]
    hrock.obj
