# The LiDAR pipeline of graphs/lidar.yaml scored on every lidar-sim scenario (seed 2: the
# classifier was trained on seed 1): human detection precision / recall per scenario
# (detection-eval) and tracking of the people (track-eval), Hungarian vs the LiDAR
# report's nearest-centroid (greedy) association side by side.
#   runtime run graphs/eval-lidar.yaml --speed max
# No background subtraction here: its model is learnt once, from the first scans of the
# first scenario, and each scenario has its own furniture.
name: eval-lidar
nodes:
  source:
    plugin: lidar-sim
    config: { scenario: all, frames: 200, seed: 2, progress: true }
  voxel:
    plugin: denoise
    inputs: { cloud: source/cloud, truth: source/truth }
    config: { gate: false, clutter: false, outlier: none, voxel_leaf: 0.08 }
  ground:
    plugin: ground-ransac
    inputs: { cloud: voxel/cloud, truth: voxel/truth }
  cluster:
    plugin: euclidean-cluster       # defaults: tolerance 0.3 m, min_size 10; or region-growing
    inputs: { cloud: ground/cloud, truth: ground/truth }
  xz:
    plugin: xz-projection
    inputs: { clusters: cluster/clusters }
  classify:
    plugin: classify-vectors
    inputs: { vectors: xz/vectors }
    config: { model: mlp }
  detection-eval:
    plugin: detection-eval
    inputs: { detections: classify/detections, truth: source/truth }
    config: { label: "detection-eval: human", class: Human, gate: 0.5, report: out/eval-lidar-detection.json }
  track:
    plugin: tracker
    inputs: { detections: classify/detections }
    config: { classes: [Human], area: [-3.0, 17.0, -6.0, 6.0], dt: 0.1, q: 1.0 }
  eval:
    plugin: track-eval
    inputs: { tracks: track/tracks, truth: source/truth }
    config: { label: "track-eval: hungarian", class: Human, rows: scenario, report: out/eval-lidar-tracking.json }
  track-greedy:
    plugin: tracker
    inputs: { detections: classify/detections }
    config: { classes: [Human], area: [-3.0, 17.0, -6.0, 6.0], dt: 0.1, q: 1.0, association: greedy }
  eval-greedy:
    plugin: track-eval
    inputs: { tracks: track-greedy/tracks, truth: source/truth }
    config: { label: "track-eval: greedy", class: Human, rows: scenario, report: out/eval-lidar-tracking-greedy.json }
compare:
  candidates: [track, track-greedy]
  metrics: [mota, idf1, id_switches, mean_error_m, gospa]
  json: out/compare-lidar.json
