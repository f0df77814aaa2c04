# A/B: DBSCAN vs Dynamic-DBSCAN on one simulated stream, each scored against the truth,
# then put side by side (table, out/compare-clustering.json and .png):
#   runtime run graphs/compare-clustering.yaml --speed max
# Any clustering node with a `cloud: PointCloud` input and a `clusters: ClusteredCloud`
# output can take a slot (--set nodes.a.plugin=...), and any node can be a candidate:
# its figures are the Metrics sent by the evaluators downstream of it.
name: compare-clustering
nodes:
  source:
    plugin: radar-sim
    config: { scenario: paper, frames: 360, seed: 1 }
  # Gate, static clutter and radius-outlier removal; its `truth` output is the truth
  # aligned to the points it kept, so the evaluators score the denoised cloud.
  denoise:
    plugin: denoise
    inputs: { cloud: source/cloud, truth: source/truth }
  a:
    plugin: dbscan
    config: { eps: 0.2, min_pts: 4 }
    inputs: { cloud: denoise/cloud }
  b:
    plugin: dynamic-dbscan
    inputs: { cloud: denoise/cloud }
  eval-a:
    plugin: cluster-eval
    config: { label: "a: dbscan eps 0.2" }
    inputs: { clusters: a/clusters, truth: denoise/truth }
  eval-b:
    plugin: cluster-eval
    config: { label: "b: dynamic-dbscan" }
    inputs: { clusters: b/clusters, truth: denoise/truth }
compare:
  candidates: [a, b]
  metrics: [accuracy, ari, v_measure, clusters_per_frame]
  chart: out/compare-clustering.png
  json: out/compare-clustering.json
