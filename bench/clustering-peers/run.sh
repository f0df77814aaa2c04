#!/usr/bin/env bash
# DBSCAN side by side: node_clustering::dbscan vs scikit-learn, petal-clustering and
# linfa-clustering on identical inputs, labels cross-checked; prints markdown tables.
#
#   bash bench/clustering-peers/run.sh [clustering-peers args: --budget S, --max-points N]
#
# Creates (or reuses) a Python venv with scikit-learn and numpy under target/venv,
# builds the binary (release; its own workspace and target/ here) and runs it.
# PYTHON=... picks the interpreter the venv is made from (default python3).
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

echo "== cargo build --release" >&2
cargo build --release
echo "== running (progress on stderr, tables on stdout)" >&2
exec target/release/clustering-peers --python "$venv/bin/python" "$@"
