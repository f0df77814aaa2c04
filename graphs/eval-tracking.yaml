# Tracking quality on the simulated set: the paper's 210 scenarios (360 frames each, seed 2,
# which no classifier or tracker setting was tuned on) through the indoor pipeline, the
# tracks scored against the truth (MOTA, IDF1, GOSPA, position error per scene type).
#   runtime run graphs/eval-tracking.yaml --speed max
name: eval-tracking
nodes:
  source:
    plugin: radar-sim
    config: { scenario: paper, frames: 360, seed: 2, progress: true }
  denoise:
    plugin: denoise
    inputs: { cloud: source/cloud, truth: source/truth }
  cluster:
    plugin: dynamic-dbscan
    inputs: { cloud: denoise/cloud }
  features:
    plugin: features
    inputs: { clusters: cluster/clusters }
  classify:
    plugin: classify
    inputs: { features: features/features }
  track:
    plugin: tracker
    inputs: { detections: classify/detections }
  eval:
    plugin: track-eval
    inputs: { tracks: track/tracks, truth: source/truth }
    config: { json: out/eval-tracking.json }
