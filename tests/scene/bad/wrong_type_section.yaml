softplan: 1
planner: prm
