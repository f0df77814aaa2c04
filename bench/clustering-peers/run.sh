#!/usr/bin/env bash
# DBSCAN side by side: node_clustering::dbscan vs Open3D, scikit-learn, petal-clustering
# and linfa-clustering on identical inputs, labels cross-checked; prints markdown tables
# (the first one is the headline: single-threaded peers, Open3D also on all cores).
#
#   bash bench/clustering-peers/run.sh [clustering-peers args: --budget S, --min-points N, --max-points N,
#                                       --skip-over S]
#
# Inputs: radar frames, the indoor scenes (1k-100k), constant-density blobs (1k-1M) and
# lidar-seg's 120k-point benchmark frame raw and through 0.08 m voxels. About 25 minutes
# on the 2-core development machine; `--max-points 100000` leaves out the 1M row.
# `--skip-over S` (default 30): a peer whose last median, scaled linearly to the next
# input of the same family, exceeds S seconds per call is skipped there (the tables say so).
#
# Creates (or reuses) a Python venv with scikit-learn, numpy and open3d-cpu under
# target/venv, builds the binary (release; its own workspace and target/ here) and runs
# it. PYTHON=... picks the interpreter the venv is made from (default python3). Without
# Open3D (no wheel for this Python, or it cannot load) the run goes on without its columns.
set -euo pipefail
cd "$(dirname "$0")"

venv=target/venv
if [ ! -x "$venv/bin/python" ]; then
    echo "== creating $venv" >&2
    mkdir -p target
    "${PYTHON:-python3}" -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import sklearn, numpy" 2>/dev/null; then
    echo "== pip install scikit-learn numpy" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check scikit-learn numpy
fi
if ! "$venv/bin/python" -c "import open3d" 2>/dev/null; then
    # open3d-cpu: the same library without the CUDA build, a smaller wheel.
    echo "== pip install open3d-cpu" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check open3d-cpu \
        || echo "open3d-cpu could not be installed; the run leaves Open3D out" >&2
fi
# The wheel links libusb-1.0 (for its RealSense support) and fails to import without it.
# (The import's output captured first: under pipefail, `python … | grep -q` fails with
# the import's own failure, so the check would never fire.)
if { "$venv/bin/python" -c "import open3d" 2>&1 || true; } | grep -q "libusb"; then
    if [ "$(id -u)" = 0 ]; then
        echo "== apt-get install libusb-1.0-0 (open3d needs it to import)" >&2
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libusb-1.0-0 >/dev/null
    else
        echo "open3d needs libusb-1.0 (Debian: sudo apt-get install libusb-1.0-0); the run leaves Open3D out" >&2
    fi
fi

echo "== cargo build --release" >&2
cargo build --release
echo "== running (progress on stderr, tables on stdout)" >&2
exec target/release/clustering-peers --python "$venv/bin/python" "$@"
