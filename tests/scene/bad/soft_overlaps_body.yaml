softplan: 1
task: {start: [-1, 0, 0], goal: [3, 0, 0]}
soft_obstacles:
  - name: organ
    position: [-0.5, 0, 0]
