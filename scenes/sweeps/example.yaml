# The example sweep of docs/sweeps.md: two planning scenes x two planners x five seeds = 20 runs.
#   softplan sweep scenes/sweeps/example.yaml            # every core; results in runs/sweep/example/
#   softplan sweep collect runs/sweep/example            # the tables again, also mid-sweep
softplan_sweep: 1
name: example
scenes: [../narrow_gap.yaml, ../plate_hole_fits.yaml]
planners: [prm, rrt_connect]
seeds: {from: 1, to: 5}
limits:
  max_wall_seconds: 120   # per run: it ends with a complete report (outcome time_budget)
