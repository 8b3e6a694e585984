softplan: 1
soft_obstacles:
  - name: organ
    position: [0, 0, 2]
    stifness: 300
    velocity: [0, 1, 0]
    radius: 0.4
