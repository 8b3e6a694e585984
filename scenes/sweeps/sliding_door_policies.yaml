# docs/planning.md, "Moving obstacles": the point-robot loop on the sliding door, waiting for the
# door against replanning around it, 20 seeds each.
#   softplan sweep scenes/sweeps/sliding_door_policies.yaml -j 2   # ~1 min on 2 cores
softplan_sweep: 1
name: sliding_door_policies
scenes: [../sliding_door.yaml]
planners: [prm]
seeds: {from: 1, to: 20}
overrides:
  planner.moving_obstacles: [wait, replan]
limits:
  max_wall_seconds: 120
