# The labelled feature dataset for the classifier: the paper's 210 scenarios × 360
# simulated frames → denoise → Dynamic-DBSCAN → per-cluster features, each cluster
# labelled by its majority truth object (drone 0, human 1, noise −1), as CSV.
#   runtime run graphs/dataset-features.yaml --speed max   (→ out/features.csv, out/features-raw.csv)
# `--set nodes.source.config.scenario=all` adds the 10 multi-object scenes.
name: dataset-features
nodes:
  source:
    plugin: radar-sim
    config: { scenario: paper, frames: 360, seed: 1, progress: true }
  denoise:
    plugin: denoise
    inputs: { cloud: source/cloud, truth: source/truth }   # truth re-emitted aligned to the kept points
  cluster:
    plugin: dynamic-dbscan
    inputs: { cloud: denoise/cloud }
  features:
    plugin: features
    inputs: { clusters: cluster/clusters }
  dataset:
    plugin: feature-dataset
    inputs: { features: features/features, clusters: cluster/clusters, truth: denoise/truth }
    config: { path: out/features.csv }
  # Hard negatives for the noise class: denoise + Dynamic-DBSCAN leave almost no clutter
  # clusters (≈70 of 88 k), too few to learn or to score "noise" on. A deliberately
  # over-segmenting DBSCAN (min_pts 2) on the raw cloud turns clutter pairs into clusters
  # (≈7 k); `train --noise-from out/features-raw.csv` adds only their noise rows.
  cluster-raw:
    plugin: dbscan
    inputs: { cloud: source/cloud }
    config: { eps: 0.4, min_pts: 2 }
  features-raw:
    plugin: features
    inputs: { clusters: cluster-raw/clusters }
  dataset-raw:
    plugin: feature-dataset
    inputs: { features: features-raw/features, clusters: cluster-raw/clusters, truth: source/truth }
    config: { path: out/features-raw.csv }
