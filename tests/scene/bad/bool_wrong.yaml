softplan: 1
planner:
  shortcut: yes
