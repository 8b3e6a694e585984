softplan: 1
planner:
  initial_milestones: 500
  max_milestones: 100
