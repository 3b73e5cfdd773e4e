#!/usr/bin/env bash
# tests/mpi/cli_single.sh MPIRUN EXAMPLES_DIR SOURCE_DIR — the examples with nothing to decompose
# (two particles, the closures) under mpirun: rank 0 runs, the others stop, so `mpirun -np 3`
# prints exactly the one report of a plain run, byte for byte.
set -euo pipefail
mpirun=$1; bin=$2; src=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
check() {
  local name=$1; shift
  "$bin/$name" "$@" > "$work/plain.out"
  "$mpirun" --oversubscribe -np 3 "$bin/$name" "$@" > "$work/mpi.out"
  if cmp -s "$work/plain.out" "$work/mpi.out" && [[ -s "$work/plain.out" ]]; then
    echo "ok   $name under mpirun -np 3: the plain run's report ($(wc -c < "$work/plain.out") bytes)"
  else
    echo "FAIL $name under mpirun -np 3 differs from the plain run"; diff "$work/plain.out" "$work/mpi.out" | head -5; exit 1
  fi
}
check binary_collision --vt 1 --json
check closure_table --model ktgf --nu 0.58 --mu 0.3 --json
check fit_closures --csv "$src/validation/medium/op_nu.csv"
