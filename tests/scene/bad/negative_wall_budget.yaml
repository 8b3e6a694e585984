softplan: 1
body: {mesh: {type: icosphere, level: 1, radius: 0.1}}
simulation:
  max_wall_seconds: -1
