# docs/planning.md, "Physics in the loop": the point-robot loop (prm with the scene's follower)
# against the three kinodynamic planners on the two scenes where the physics decides, 20 seeds.
#   softplan sweep scenes/sweeps/physics_in_the_loop.yaml -j 2     # ~6 min on 2 cores
softplan_sweep: 1
name: physics_in_the_loop
scenes: [../ledge.yaml, ../slow_gap.yaml]
planners: [prm, kinodynamic_rrt, sst, kpiece]
seeds: {from: 1, to: 20}
limits:
  max_wall_seconds: 120
