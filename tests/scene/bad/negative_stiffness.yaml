softplan: 1
body:
  stiffness: -3
