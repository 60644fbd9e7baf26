# Sourced by the bench scripts: require_built SCRIPT BUILD_DIR PROGRAM...
# stops the calling script with exit 2 and the command that builds it when
# one of the programs it times is not built.
require_built() {
  local script=$1 build=$2
  shift 2
  local program
  for program in "$@"; do
    if [[ ! -x $program ]]; then
      echo "$script: $program not built (cmake --build $build --target $(basename "$program"))" >&2
      exit 2
    fi
  done
}
