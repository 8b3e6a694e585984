#!/usr/bin/env bash
# Installs the build into a fresh prefix and searches every installed file, and the strings of
# the installed `softplan` binary, for what must not ship: (a) the build machine's source or build
# folder (an installed program must not depend on where it was built), (b) references to an issue
# tracker that is not part of the package (the word issue or issues, an optional #, a number; any
# case). The files git tracks in SOURCE_DIR are searched for (b) as well.
# Every finding is listed as FILE:LINE: TEXT (a binary file: FILE: STRING), then the test fails.
# Usage: installed_files_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$(cd "$1" && pwd -P)
source=$(cd "$2" && pwd -P)
work=$3
rm -rf "$work"
mkdir -p "$work"
work=$(cd "$work" && pwd -P)
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
test -x "$prefix/bin/softplan"

tracker='issues?[[:space:]]*#?[0-9]+'
findings="$work/findings.txt"
: > "$findings"

# Text files: each matching line with its number. Binary files: each matching printable string.
search() {  # search LABEL GREP_OPTION PATTERN
  local label=$1 option=$2 pattern=$3 file
  while IFS= read -r -d '' file; do
    if grep -Iq . "$file" 2>/dev/null || [ ! -s "$file" ]; then
      grep -n "$option" -e "$pattern" -- "$file" | sed "s|^|$label: ${file#"$prefix"/}:|" \
        >> "$findings" || true
    else
      strings -a -n 6 -- "$file" | grep "$option" -e "$pattern" |
        sed "s|^|$label: ${file#"$prefix"/}: |" >> "$findings" || true
    fi
  done < <(find "$prefix" -type f -print0 | sort -z)
}

search "build path" -F "$source"
if [ "$build" != "$source" ] && [ "${build#"$source"/}" = "$build" ]; then
  search "build path" -F "$build"
fi
search "tracker reference" -iE "$tracker"

# The binary once more on its own, so that its strings are checked even if it were not found
# among the installed files above.
strings -a -n 6 "$prefix/bin/softplan" | grep -F -e "$source" -e "$build" |
  sed "s|^|build path: bin/softplan (strings): |" >> "$findings" || true
# The source tree: every file git tracks (skipped outside a git checkout).
if git -C "$source" rev-parse --git-dir > /dev/null 2>&1; then
  git -C "$source" grep -n -I -i -E "$tracker" -- . | sed "s|^|tracker reference: source: |" \
    >> "$findings" || true
fi
sort -u -o "$findings" "$findings"

if [ -s "$findings" ]; then
  echo "installed_files_test: $(wc -l < "$findings") finding(s) in $prefix:"
  cat "$findings"
  echo "by build path $(grep -c '^build path' "$findings" || true)," \
       "by tracker reference $(grep -c '^tracker reference' "$findings" || true)"
  exit 1
fi
echo "installed_files_test: no build path or tracker reference in $(find "$prefix" -type f | wc -l) installed files"
