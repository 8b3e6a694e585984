softplan: 1
task: {start: [-3, 0, 0], goal: [3, 0, 0]}
soft_obstacles:
  - name: curtain
    mesh: {type: sheet, size: [1, 2], resolution: 4}
    position: [0, 0, 0]
    rotation_deg: [0, 90, 0]
    anchors:
      - {min: [-0.1, 0.9, -0.6], max: [0.1, 1.1, 0.6]}
      - {min: [0.5, 0.9, -0.6], max: [0.7, 1.1, 0.6]}
