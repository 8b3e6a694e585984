softplan: 1
---
softplan: 1
