softplan: 1
body:
  mass: 1.0
    stiffness: 100
