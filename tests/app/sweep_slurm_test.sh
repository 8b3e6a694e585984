#!/usr/bin/env bash
# `softplan sweep --slurm` against a real single-node Slurm cluster (slurm_cluster.sh starts it in
# a scratch folder): a small sweep is submitted as an array job, runs to completion, and `sweep
# collect` gives the same sweep.csv as the local pool (timing columns aside). Fails, never skips,
# when the cluster cannot start. Needs root (or password-less sudo), slurm-wlm and munge
# (scripts/install-deps.sh).
# Usage: sweep_slurm_test.sh SOFTPLAN SOURCE_DIR
set -euo pipefail
softplan=$1
source_dir=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
cluster=$work/cluster
mkdir -p "$cluster"
# The daemons need root; a developer who is not root but may sudo without a password gets them
# through sudo (the sweep itself and sbatch run as the developer).
as_root=()
if [ "$(id -u)" -ne 0 ] && sudo -n true 2>/dev/null; then as_root=(sudo -n); fi
cleanup() {
  "${as_root[@]}" bash "$here/slurm_cluster.sh" stop "$cluster" || true
  "${as_root[@]}" rm -rf "$work"
}
trap cleanup EXIT

eval "$("${as_root[@]}" bash "$here/slurm_cluster.sh" start "$cluster")"
echo "cluster up: $(sinfo -h -o '%P %D %T %c CPUs')"

cat > "$work/spec.yaml" <<SPEC
softplan_sweep: 1
name: slurm_check
scenes: [$source_dir/scenes/no_path.yaml, $source_dir/scenes/plate_hole_fits.yaml]
planners: [prm, rrt_connect]
seeds: [1, 2]
SPEC

submitted=$("$softplan" sweep "$work/spec.yaml" --slurm --chunk 3 --out "$work/slurm")
echo "$submitted"
job=$(sed -n 's/^submitted job \([0-9]*\):.*/\1/p' <<< "$submitted")
[ -n "$job" ] || { echo "no job id in: $submitted" >&2; exit 1; }
grep -q '^#SBATCH --array=0-2$' "$work/slurm/sweep.sbatch"  # 8 runs in chunks of 3

deadline=$((SECONDS + 600))
while [ -n "$(squeue -h -j "$job" 2>/dev/null)" ]; do
  if [ $SECONDS -gt $deadline ]; then
    squeue; echo "the array job did not finish in 600 s" >&2; exit 1
  fi
  sleep 1
done
for out in "$work"/slurm/slurm/task_*.out; do echo "--- $out"; cat "$out"; done
[ "$(ls "$work"/slurm/slurm/task_*.out | wc -l)" -eq 3 ] || { echo "expected 3 task logs" >&2; exit 1; }

"$softplan" sweep collect "$work/slurm" --no-plots | tee "$work/collect.txt"
grep -q "8 of 8 runs finished" "$work/collect.txt"
"$softplan" sweep "$work/spec.yaml" --out "$work/local" -j 2 --no-plots -q > /dev/null

python3 - "$work/slurm/sweep.csv" "$work/local/sweep.csv" <<'PY'
import csv, sys
timing = {"wall_seconds", "roadmap.plan_seconds", "run_wall_seconds"}
def table(path):
    rows = list(csv.DictReader(open(path)))
    return [{k: v for k, v in r.items() if k not in timing} for r in rows]
cluster, local = table(sys.argv[1]), table(sys.argv[2])
assert len(cluster) == len(local) == 8, (len(cluster), len(local))
assert all(r["run_state"] == "finished" for r in cluster), [r["run_state"] for r in cluster]
for a, b in zip(cluster, local):
    diff = {k: (a[k], b.get(k)) for k in a if a[k] != b.get(k)}
    assert not diff, diff
print("sweep.csv from Slurm == sweep.csv from the local pool (8 runs, timings aside)")
PY
