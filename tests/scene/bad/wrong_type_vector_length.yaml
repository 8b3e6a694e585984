softplan: 1
body:
  velocity: [1, 2]
