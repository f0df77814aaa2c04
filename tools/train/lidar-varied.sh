#!/usr/bin/env bash
# Builds the varied LiDAR candidate datasets (graphs/dataset-lidar-varied.yaml) and trains
# the `mlp-varied` person classifier on them: seeds 1, 3, 4, 5, 8 and 9 for training, seed 2 (other layouts,
# other sensor heights, one sensor/height pair never trained on) held out for testing.
#   tools/train/lidar-varied.sh [out-dir] [--set key=value ...]   # default out/lidar-varied;
#                                  # the --set arguments go to every run
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/lidar-varied}
shift || true
extra=("$@")
mkdir -p "$out"
run() { # split seed scenario preset height frames; the CSV is named after them
  local h name
  h=$(LC_ALL=C printf '%.2f' "$5")
  name="$1-${4%-64}-${h/./}"             # train-vlp16-173, train-os1-060
  [ "$3" = all ] && name="$1-room-$4"     # train-room-vlp16
  [ "$2" = 1 ] || [ "$2" = 2 ] || name+="-s$2"
  echo "== seed $2 $3 $4 at $5 m, $6 frames -> $out/$name.csv"
  ./target/release/runtime run graphs/dataset-lidar-varied.yaml --speed max \
    --set nodes.lidar.config.seed="$2" --set nodes.lidar.config.scenario="$3" \
    --set nodes.lidar.config.preset="$4" --set nodes.lidar.config.sensor_height="$5" \
    --set nodes.lidar.config.frames="$6" --set nodes.dataset.config.path="$out/$name.csv" "${extra[@]}" \
    | grep -E "person-candidates:|vector-dataset:"
}
seed() { # split seed room-height room-frames preset:height ... (outdoor, 100 frames each)
  local split=$1 s=$2
  run "$split" "$s" all vlp16 "$3" "$4"
  shift 4
  for r in "$@"; do run "$split" "$s" outdoor "${r%:*}" "${r#*:}" 100; done
}
# Training: seeds 1, 3, 4, 5, 8 and 9.
seed train 1 0.8 200 vlp16:1.73 vlp16:0.8 hdl32:1.2 hdl64:1.73 os1-64:0.6
seed train 3 1.0 100 vlp16:1.2 hdl64:2.0 hdl32:1.73
# Seeds 4 and 5: more layouts (the classifier trained on seeds 1 and 3 alone learnt their
# cars and trees, not cars and trees).
seed train 4 0.6 100 vlp16:1.0 hdl64:1.5 os1-64:1.73
seed train 5 0.8 100 vlp16:1.5 hdl32:0.8 hdl64:1.73
# Seeds 8 and 9: more layouts again, and more far people on a 16-beam sensor (the rooms'
# person-far scene and the outdoor streets at 13-25 m were the classifier's misses).
seed train 8 0.8 100 vlp16:1.73 hdl64:1.73 os1-64:1.2
seed train 9 1.2 100 vlp16:0.6 hdl64:1.9 hdl32:1.73
# Held out: seed 2, other heights, and os1-64 at 1.0 m / hdl32 at 2.0 m never trained on.
seed test 2 0.8 200 vlp16:1.73 hdl64:1.73 hdl32:2.0 os1-64:1.0
for split in train test; do
  first=$(ls "$out"/$split-*.csv | head -1)
  { head -1 "$first"; for f in "$out"/$split-*.csv; do tail -n +2 "$f"; done; } > "$out/$split.csv"
  echo "$out/$split.csv: $(($(wc -l < "$out/$split.csv") - 1)) rows"
done
