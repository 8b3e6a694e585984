body:
  mass: 1.0
