softplan: 1
planner:
  type: prn
