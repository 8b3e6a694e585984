softplan: 1
task: {start: [-3, 0, 0], goal: [3, 0, 0]}
soft_obstacles:
  - name: organ
    position: [0, 0, 0]
    limits: {max_spring_strain: 0, min_volume_ratio: 1.5}
