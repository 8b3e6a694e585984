#!/usr/bin/env bash
# The installed API is small and self-contained: installs the build into a fresh prefix and checks
# that its headers are only include/softplan (at most MAX_HEADERS files, MAX_LINES lines), that
# each one compiles on its own against the prefix alone, and that none includes a third-party
# header (OMPL, Bullet, GL, YAML, Eigen, JSON, Assimp). Usage:
#   installed_headers_test.sh BUILD_DIR WORK_DIR [MAX_HEADERS [MAX_LINES]]
set -euo pipefail
build=$1
work=$2
max_headers=${3:-25}
max_lines=${4:-2100}
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
include="$prefix/include"
fail=0

others=$(find "$include" -type f ! -path "$include/softplan/*" | sed "s|^$include/||")
if [ -n "$others" ]; then
  echo "installed beside include/softplan: $others"
  fail=1
fi
mapfile -t headers < <(cd "$include" && find softplan -type f | sort)
lines=$(cd "$include" && cat "${headers[@]}" | wc -l)
echo "installed headers: ${#headers[@]} (at most $max_headers), $lines lines (at most $max_lines)"
if [ "${#headers[@]}" -gt "$max_headers" ] || [ "$lines" -gt "$max_lines" ]; then fail=1; fi

for h in "${headers[@]}"; do
  if grep -nE '#include *<(ompl|Bullet|btBullet|bullet|GL/|EGL/|yaml-cpp|Eigen|nlohmann|assimp|tiny_)' \
      "$include/$h"; then
    echo "$h: includes a third-party header"
    fail=1
  fi
  if ! printf '#include "%s"\n' "$h" | c++ -std=c++20 -fsyntax-only -Wall -Wextra -Werror \
      -I "$include" -x c++ - > "$work/compile.log" 2>&1; then
    echo "$h: does not compile on its own against the installed prefix:"
    head -5 "$work/compile.log"
    fail=1
  fi
done
if [ "$fail" -ne 0 ]; then
  echo "installed_headers_test: FAILED"
  exit 1
fi
echo "installed_headers_test: ${#headers[@]} headers, each compiles alone against the prefix"
