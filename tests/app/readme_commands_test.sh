#!/usr/bin/env bash
# Runs the README's "Commands" block as written, line by line and in order, in a scratch folder
# whose build/bin/softplan is the built CLI and whose scenes/ is the checkout's. `bench` is left
# out (it measures for a minute). Usage: readme_commands_test.sh SOFTPLAN SOURCE_DIR
set -euo pipefail
softplan=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/build/bin"
ln -s "$softplan" "$work/build/bin/softplan"
ln -s "$source_dir/scenes" "$work/scenes"

# The first ```sh block after "## Commands": its lines that start a command.
mapfile -t lines < <(awk '/^## Commands/ {found = 1} found && /^```sh/ {inside = 1; next}
                          inside && /^```/ {exit} inside && /^build\/bin\/softplan/ {print}' \
                         "$source_dir/README.md")
if [ "${#lines[@]}" -lt 8 ]; then
  echo "found ${#lines[@]} command lines in the README's Commands block; expected 8 or more" >&2
  exit 1
fi
ran=0
cd "$work"
for line in "${lines[@]}"; do
  command=${line%%  #*}  # the comment after the command
  case "$command" in *" bench"*) echo "skipped: $command"; continue ;; esac
  echo "+ $command"
  if ! bash -c "$command" > "$work/output.txt" 2>&1; then
    cat "$work/output.txt" >&2
    echo "README command failed: $command" >&2
    exit 1
  fi
  ran=$((ran + 1))
done
# What the lines say they write.
for f in runs/narrow_gap/report.json runs/narrow_gap/run.mp4 runs/narrow_gap/frames/frame_00000.png \
         runs/narrow_gap/view/index.html runs/drop_high_pressure/report.json \
         runs/compare/drop_low_pressure/compare.json runs/sweep/example/sweep.csv; do
  [ -s "$f" ] || { echo "missing after the README's commands: $f" >&2; exit 1; }
done
echo "ran $ran README commands"
