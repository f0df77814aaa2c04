# Tracking quality on the simulated set: the paper's 210 scenarios (360 frames each, seed 2,
# which no classifier or tracker setting was tuned on) through the indoor pipeline, the
# tracks scored against the truth (MOTA, IDF1, GOSPA, position error per scene type), for
# the Hungarian association and the LiDAR report's greedy nearest-centroid one side by side.
#   runtime run graphs/eval-tracking.yaml --speed max
# Tracker settings as in graphs/indoor.yaml (tuned on seed 1: --set nodes.source.config.seed=1).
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
    config: { q: 3.0, radial_offset: { human: 0.1 } }
  eval:
    plugin: track-eval
    inputs: { tracks: track/tracks, truth: source/truth }
    config: { label: "track-eval: hungarian", report: out/eval-tracking.json }
  track-greedy:
    plugin: tracker
    inputs: { detections: classify/detections }
    config: { q: 3.0, radial_offset: { human: 0.1 }, association: greedy }
  eval-greedy:
    plugin: track-eval
    inputs: { tracks: track-greedy/tracks, truth: source/truth }
    config: { label: "track-eval: greedy", report: out/eval-tracking-greedy.json }
compare:
  candidates: [track, track-greedy]
  metrics: [mota, idf1, id_switches, mean_error_m, gospa, idf1/human, mean_error_m/human, idf1/drone, idf1/above]
  json: out/compare-tracking.json
