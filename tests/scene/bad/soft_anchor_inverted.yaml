softplan: 1
soft_obstacles:
  - name: pad
    position: [0, 0, 2]
    anchors:
      - {min: [0, 0, 2], max: [-1, 1, 3]}
      - {min: [0, 0, 2]}
