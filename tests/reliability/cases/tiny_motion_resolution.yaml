# A motion resolution of 1 nm in a 3.5 m world: one edge check would test 3.5e9 states.
softplan: 1
world: {bounds: {min: [-1, -1, -1], max: [1, 1, 1]}, gravity: [0, 0, 0]}
body: {mesh: {type: icosphere, level: 1, radius: 0.1}, mass: 0.2}
task: {start: [-0.6, 0, 0], goal: [0.6, 0, 0]}
planner: {motion_resolution: 1.0e-9}
