softplan: 1
body:
  mass: !!str 5
  stiffness: !<tag:yaml.org,2002:str> 300
