#!/usr/bin/env bash
# A sweep's OMPL benchmark logs read by the real `ompl_benchmark_statistics` (Debian's
# ompl-demos) into the SQLite database Planner Arena reads; the database must hold one experiment
# per scene, the sweep's configurations as planners, and each configuration's runs with the
# successes sweep.csv counts.
# Usage: sweep_ompl_test.sh SOFTPLAN SOURCE_DIR
set -euo pipefail
softplan=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

command -v ompl_benchmark_statistics >/dev/null \
  || { echo "ompl_benchmark_statistics not found (apt-get install ompl-demos)" >&2; exit 1; }

cat > "$work/spec.yaml" <<SPEC
softplan_sweep: 1
name: ompl_check
scenes: [$source_dir/scenes/no_path.yaml, $source_dir/scenes/plate_hole_fits.yaml]
planners: [prm, rrt_connect, lazy_prm]
seeds: [1, 2]
SPEC
"$softplan" sweep "$work/spec.yaml" --out "$work/out" -j 2 --no-plots -q > "$work/sweep.txt"
ls "$work/out/ompl"
# The statistics script imports matplotlib at its top; a fresh HOME keeps its cache out of ~.
HOME=$work MPLBACKEND=Agg ompl_benchmark_statistics "$work"/out/ompl/*.log -d "$work/sweep.db" \
  > "$work/statistics.txt"

python3 - "$work/sweep.db" "$work/out/sweep.csv" <<'PY'
import csv, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = list(csv.DictReader(open(sys.argv[2])))
experiments = dict(db.execute("SELECT name, id FROM experiments"))
assert sorted(experiments) == ["no_path", "plate_hole_fits"], experiments
planners = sorted(name for (name,) in db.execute("SELECT name FROM plannerConfigs"))
assert planners == ["lazy_prm", "prm", "rrt_connect"], planners
for scene, experiment in experiments.items():
    for planner in ["prm", "rrt_connect", "lazy_prm"]:
        (runs, solved) = db.execute(
            "SELECT count(*), sum(solved) FROM runs JOIN plannerConfigs p ON p.id = plannerid "
            "WHERE experimentid = ? AND p.name = ?", (experiment, planner)).fetchone()
        mine = [r for r in rows if r["scene_name"] == scene and r["configuration"] == planner]
        assert runs == len(mine) == 2, (scene, planner, runs, len(mine))
        successes = sum(r["success"] == "true" for r in mine)
        assert solved == successes, (scene, planner, solved, successes)
# The outcome enum reads back as names: no_path's runs end on the roadmap budget.
names = dict(db.execute("SELECT value, description FROM enums WHERE name = 'outcome'"))
outcomes = {names[v] for (v,) in db.execute(
    "SELECT outcome FROM runs WHERE experimentid = ?", (experiments["no_path"],))}
assert outcomes == {"roadmap_budget"}, outcomes
times = [t for (t,) in db.execute("SELECT time FROM runs")]
assert len(times) == 12 and all(t is not None and t > 0 for t in times), times
print("ompl_benchmark_statistics: 2 experiments, 3 planners, 12 runs, as sweep.csv says")
PY
