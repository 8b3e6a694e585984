softplan: 1
body:
  restitution: 1.5
