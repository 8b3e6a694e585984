softplan: 1
body:
  colour: red
