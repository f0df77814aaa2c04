# The LiDAR person classifier at run time: lidar-sim (seed 2, not trained on) → voxel →
# ground-ransac → euclidean-cluster → xz-projection → classify-vectors (models/mlp.onnx)
# → detections (class Human / NonHuman, score, position, extent) to a JSONL file.
#   runtime run graphs/lidar-classify.yaml --speed max      (→ out/lidar-detections.jsonl)
name: lidar-classify
nodes:
  lidar:
    plugin: lidar-sim
    config: { scenario: person-and-cart, frames: 200, seed: 2 }
  voxel:
    plugin: denoise
    inputs: { cloud: lidar/cloud, truth: lidar/truth }   # truth wired only so the joins have a partner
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
  classify:
    plugin: classify-vectors
    inputs: { vectors: xz/vectors }
    config: { model: mlp }
  out:
    plugin: jsonl-sink
    inputs: { in: classify/detections }
    config: { path: out/lidar-detections.jsonl }
