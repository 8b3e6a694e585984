softplan: 1
body:
  mass: heavy
