softplan: 1
task: {start: [-3, 0, 0], goal: [3, 0, 0]}
soft_obstacles:
  - name: curtain
    mesh: {type: sheet, size: [1, 2]}
    position: [0, 0, 0]
    gas_amount: 5
    limits: {max_spring_strain: 0.5, min_volume_ratio: 0.9}
