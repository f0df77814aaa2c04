#!/usr/bin/env bash
# open3d and node-lidar-seg side by side on the same seeded 120k-point frame:
# voxel 0.1 m -> ground plane (RANSAC, 0.15 m, 100 iterations) -> clustering (0.3 m, 10).
#
#   bash bench/lidar-open3d/run.sh [--runs N]
#
# Creates (or reuses) a venv with open3d-cpu and numpy in bench/lidar-open3d/.venv
# (git-ignored), builds the two examples (release), writes the frame and runs bench.py.
# PYTHON=... picks the interpreter the venv is made from (default python3).
# CARGO_TARGET_DIR is honoured (default: the workspace's target/).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    echo "== creating $venv" >&2
    "${PYTHON:-python3}" -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import open3d, numpy" 2>/dev/null; then
    echo "== pip install open3d-cpu numpy" >&2
    # open3d-cpu: the same library without the CUDA build, a smaller wheel. A failure
    # here is not fatal: bench.py then times the Rust side only and says why.
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check open3d-cpu numpy \
        || "$venv/bin/python" -m pip install --quiet --disable-pip-version-check numpy \
        || { echo "numpy could not be installed either; bench.py needs it" >&2; exit 1; }
fi

echo "== cargo build --release (examples write_bench_frame, bench_frame)" >&2
cd "$root"
cargo build --release -p node-lidar-seg --example write_bench_frame --example bench_frame
target="${CARGO_TARGET_DIR:-$root/target}/release/examples"
frame="$(mktemp --suffix=.bin)"
trap 'rm -f "$frame"' EXIT
"$target/write_bench_frame" "$frame"
echo "== running" >&2
"$venv/bin/python" "$here/bench.py" "$frame" "$target/bench_frame" "$@"
