softplan: 1
body:
  position: [0, 1, 0
  mass: 1.0
