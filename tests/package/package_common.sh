# Sourced by the package tests: what they all need from the source tree and their scratch folder.

# The version CMakeLists.txt declares, project(softplan VERSION x.y.z): the one place it is kept.
project_version() {  # project_version SOURCE_DIR
  sed -nE 's/^project\(softplan VERSION ([0-9]+\.[0-9]+\.[0-9]+).*/\1/p' "$1/CMakeLists.txt"
}

# An empty scratch folder at DIR (whatever an earlier run left is removed); prints its absolute
# path with links resolved.
fresh_work_dir() {  # fresh_work_dir DIR
  rm -rf "$1"
  mkdir -p "$1"
  (cd "$1" && pwd -P)
}
