# A planning run that would go on for days of wall time: a follower too weak to move the body
# and no stall detection in practice. The hostile corpus stops it with a signal or a wall-clock
# budget and checks what it leaves.
softplan: 1
world: {bounds: {min: [-1, -1, -1], max: [1, 1, 1]}, gravity: [0, 0, 0]}
body: {mesh: {type: icosphere, level: 1, radius: 0.1}, mass: 0.2}
task: {start: [-0.6, 0, 0], goal: [0.6, 0, 0]}
planner: {initial_milestones: 50}
follower: {speed: 1.0e-4, force: 1.0e-3, stall_time: 1.0e6}
simulation: {dt: 1.0e-3, max_time: 1.0e6}
