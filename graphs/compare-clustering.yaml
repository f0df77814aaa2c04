# A/B: DBSCAN vs Dynamic-DBSCAN on one simulated stream, each scored against the truth.
#   runtime run graphs/compare-clustering.yaml --speed max
# Any clustering node with a `cloud: PointCloud` input and a `clusters: ClusteredCloud`
# output can take either slot: --set nodes.a.plugin=... (the side-by-side `compare` sink
# and the (alpha, beta) sweep are still to come, issue #4).
name: compare-clustering
nodes:
  source:
    plugin: radar-sim
    config: { scenario: paper, frames: 360, seed: 1 }
  a:
    plugin: dbscan
    config: { eps: 0.2, min_pts: 4 }
    inputs: { cloud: source/cloud }
  b:
    plugin: dynamic-dbscan
    inputs: { cloud: source/cloud }
  eval-a:
    plugin: cluster-eval
    config: { label: "a: dbscan eps 0.2" }
    inputs: { clusters: a/clusters, truth: source/truth }
  eval-b:
    plugin: cluster-eval
    config: { label: "b: dynamic-dbscan" }
    inputs: { clusters: b/clusters, truth: source/truth }
