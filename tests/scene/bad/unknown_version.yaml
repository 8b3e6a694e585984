softplan: 2
