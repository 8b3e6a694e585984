softplan: 1
planner:
  soft_cost: -2
  soft_obstacles: ignore
