# docs/planning.md, "Physics in the loop" and "Moving obstacles": the point-robot loop (prm, with
# each scene's follower and planner.moving_obstacles: wait) against the three kinodynamic planners
# on the three scenes where the physics decides, 20 seeds each.
#   softplan sweep scenes/sweeps/physics_in_the_loop.yaml -j 2     # ~10 min on 2 cores
softplan_sweep: 1
name: physics_in_the_loop
scenes: [../ledge.yaml, ../slow_gap.yaml, ../sliding_door.yaml]
planners: [prm, kinodynamic_rrt, sst, kpiece]
seeds: {from: 1, to: 20}
limits:
  max_wall_seconds: 120
