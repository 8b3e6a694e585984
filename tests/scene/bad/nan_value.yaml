softplan: 1
body:
  stiffness: .nan
