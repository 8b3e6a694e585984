softplan: 1
body:
  mass: 0
