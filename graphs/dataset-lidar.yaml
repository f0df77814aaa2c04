# The labelled LiDAR person-candidate dataset for the 400-hidden-unit classifier: the 15
# lidar-sim scenarios × 200 frames → voxel filter (denoise as a pure 0.08 m voxel grid) →
# RANSAC ground removal → Euclidean clustering → person-sized clusters as 52 × 30 XZ
# images → CSV labelled by each cluster's majority truth object (human 1, non-human 0,
# noise −1).
#   runtime run graphs/dataset-lidar.yaml --speed max          (→ out/lidar-vectors.csv, seed 1: training)
#   runtime run graphs/dataset-lidar.yaml --speed max --set nodes.lidar.config.seed=2 \
#       --set nodes.dataset.config.path=out/lidar-vectors-seed2.csv       (the test set)
name: dataset-lidar
nodes:
  lidar:
    plugin: lidar-sim
    config: { scenario: all, frames: 200, seed: 1 }
  voxel:
    plugin: denoise
    inputs: { cloud: lidar/cloud, truth: lidar/truth }
    # A pure voxel filter: the gate, clutter and outlier stages are radar-specific.
    config: { gate: false, clutter: false, outlier: none, voxel_leaf: 0.08 }
  ground:
    plugin: ground-ransac
    inputs: { cloud: voxel/cloud, truth: voxel/truth }
  cluster:
    plugin: euclidean-cluster
    inputs: { cloud: ground/cloud, truth: ground/truth }
    config: { tolerance: 0.3, min_size: 10 }
  xz:
    plugin: xz-projection
    inputs: { clusters: cluster/clusters }
  dataset:
    plugin: vector-dataset
    inputs: { vectors: xz/vectors, clusters: cluster/clusters, truth: cluster/truth }
    config: { path: out/lidar-vectors.csv, width: 1560 }
