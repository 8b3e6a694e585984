# 10^8 propagations of a 642-node body: the kinodynamic snapshot store could reach about 6 TB;
# refused up front with the estimate.
softplan: 1
world: {bounds: {min: [-1, -1, -1], max: [1, 1, 1]}, gravity: [0, 0, 0]}
body: {mesh: {type: icosphere, level: 3, radius: 0.1}, mass: 0.2}
task: {start: [-0.6, 0, 0], goal: [0.6, 0, 0]}
planner: {type: kinodynamic_rrt, kinodynamic: {max_propagations: 100000000}}
