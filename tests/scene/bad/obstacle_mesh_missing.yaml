softplan: 1
obstacles:
  - type: mesh
    path: meshes/no_such_rock.obj
