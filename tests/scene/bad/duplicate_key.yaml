softplan: 1
body:
  mass: 1.0
  mass: 2.0
