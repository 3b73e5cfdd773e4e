#!/usr/bin/env bash
# The test command of the README: install what is missing, configure, build, run every test,
# then build a tiny consumer project against the *installed* package (find_package(rheodem)).
# Every test includes the Python module's (ctest -R python) and the VTK reader's (io_vtk_reader).
set -euo pipefail
cd "$(dirname "$0")/.."
# the Python module and its tests (pybind11, pytest, numpy), the VTK reader test (python3-vtk9)
# and the MPI build and tests (Open MPI: -DRHEODEM_MPI=ON, ctest -R mpi under mpirun)
bash scripts/deps.sh python3 python3-dev pybind11-dev python3-pybind11 python3-pytest python3-numpy python3-vtk9 openmpi-bin libopenmpi-dev
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRHEODEM_BUILD_TESTS=ON -DRHEODEM_BUILD_EXAMPLES=ON \
      -DRHEODEM_BUILD_BENCH=OFF -DRHEODEM_BUILD_PYTHON=ON -DRHEODEM_MPI=ON -DPython_EXECUTABLE=/usr/bin/python3 ${CMAKE_ARGS:-}
cmake --build "$build" -j "$jobs"
(cd "$build" && ctest --output-on-failure -j "$jobs")

# Consumer check: install into a temporary prefix and build tests/consumer against it.
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S tests/consumer -B "$prefix/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$prefix/consumer-build" -j "$jobs"
"$prefix/consumer-build/consumer"
# and its law over MPI ranks (the package was built with RHEODEM_MPI; CI runs as root)
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 \
  mpirun --oversubscribe -np 3 "$prefix/consumer-build/consumer_mpi"
