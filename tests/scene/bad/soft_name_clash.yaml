softplan: 1
task: {start: [-3, 0, 0], goal: [3, 0, 0]}
obstacles:
  - {type: box, name: pillar, center: [0, -3, 3], half_extents: [0.5, 0.5, 0.5]}
soft_obstacles:
  - {name: cushion, position: [0, 0, 2]}
  - {name: pillar, position: [0, 0, -2]}
  - {name: cushion, position: [2, 2, 2]}
