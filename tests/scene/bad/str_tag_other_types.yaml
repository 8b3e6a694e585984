softplan: 1
world:
  gravity: [0, !!str -9.81, 0]
planner:
  shortcut: !!str true
  initial_milestones: !!str 100
render:
  width: !!float 640
  fps: !fps 30
