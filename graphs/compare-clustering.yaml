# DBSCAN vs Dynamic-DBSCAN vs HDBSCAN (and Dynamic-DBSCAN behind denoise) on one simulated stream (the paper's 210 scenarios
# x 360 frames), each scored against the truth, then put side by side:
#   runtime run graphs/compare-clustering.yaml        (--speed max is not needed: no rate_hz)
# prints one table and writes out/compare-clustering.json and .png.
#
# seed 2 is held out: every tuned value below (and Dynamic-DBSCAN's defaults) was chosen
# on seed 1 (graphs/sweep-*.yaml, nodes/eval/examples/why_wrong/).
# Any node with a `cloud: PointCloud` input and a `clusters: ClusteredCloud` output can
# take a slot (--set nodes.dynamic.plugin=...), and any node can be a candidate: its
# figures are the Metrics sent by the evaluators downstream of it.
name: compare-clustering
nodes:
  source:
    plugin: radar-sim
    config: { scenario: paper, frames: 360, seed: 2 }
  # The paper's kind of baseline: one fixed eps for every frame.
  dbscan:
    plugin: dbscan
    config: { eps: 0.2, min_pts: 4 }
    inputs: { cloud: source/cloud }
  # The best fixed eps for this data (grid over eps, min_pts, z_scale on seed 1).
  dbscan-tuned:
    plugin: dbscan
    config: { eps: 0.4, min_pts: 3, z_scale: 0.5 }
    inputs: { cloud: source/cloud }
  # The variable-density peer, tuned the same way (crate defaults: 19.7 % on seed 1).
  hdbscan:
    plugin: hdbscan
    config: { z_scale: 0.5, cluster_selection_epsilon: 0.5 }
    inputs: { cloud: source/cloud }
  dynamic:
    plugin: dynamic-dbscan
    inputs: { cloud: source/cloud }
  # The same Dynamic-DBSCAN behind the denoise node (gate, static clutter, radius
  # outliers), scored against the truth of the points denoise kept: an object all of
  # whose points were removed no longer counts (see objects_per_frame).
  denoise:
    plugin: denoise
    inputs: { cloud: source/cloud, truth: source/truth }
  denoised-dynamic:
    plugin: dynamic-dbscan
    inputs: { cloud: denoise/cloud }
  eval-denoised-dynamic:
    plugin: cluster-eval
    config: { label: "denoise + dynamic-dbscan", print: false }
    inputs: { clusters: denoised-dynamic/clusters, truth: denoise/truth }
  eval-dbscan:
    plugin: cluster-eval
    config: { label: "dbscan eps 0.2", print: false }
    inputs: { clusters: dbscan/clusters, truth: source/truth }
  eval-dbscan-tuned:
    plugin: cluster-eval
    config: { label: "dbscan eps 0.4 z 0.5 min_pts 3", print: false }
    inputs: { clusters: dbscan-tuned/clusters, truth: source/truth }
  eval-hdbscan:
    plugin: cluster-eval
    config: { label: "hdbscan", print: false }
    inputs: { clusters: hdbscan/clusters, truth: source/truth }
  eval-dynamic:
    plugin: cluster-eval
    config: { label: "dynamic-dbscan", print: false }
    inputs: { clusters: dynamic/clusters, truth: source/truth }
compare:
  candidates: [dbscan, dbscan-tuned, hdbscan, dynamic, denoised-dynamic]
  metrics: [accuracy, accuracy_detectable, accuracy/human, accuracy/drone, accuracy/above, split/human, merged/above, ari, clusters_per_frame, objects_per_frame]
  chart: out/compare-clustering.png
  json: out/compare-clustering.json
