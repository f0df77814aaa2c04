# Training rows for the LiDAR person classifier of graphs/lidar-real.yaml: the candidates
# that pipeline makes (range-aware clusters → person-candidates → 52 × 30 images), from
# the simulator's rooms and outdoor scenes with 16-, 32- and 64-beam sensors at several
# heights. One run per sensor; tools/train/lidar-varied.sh runs them all and trains.
#
#   runtime run graphs/dataset-lidar-varied.yaml --speed max \
#       --set nodes.lidar.config.scenario=outdoor --set nodes.lidar.config.preset=hdl64 \
#       --set nodes.lidar.config.sensor_height=1.73 --set nodes.dataset.config.path=out/v-hdl64.csv
name: dataset-lidar-varied

nodes:
  lidar:
    plugin: lidar-sim
    config: { scenario: outdoor, frames: 100, seed: 1 }
  voxel:
    plugin: denoise
    inputs: { cloud: lidar/cloud, truth: lidar/truth }
    config: { gate: false, clutter: false, outlier: none, voxel_leaf: 0.08 }
  ground:
    plugin: ground-ransac
    inputs: { cloud: voxel/cloud, truth: voxel/truth }
  cluster:
    plugin: euclidean-cluster       # as in graphs/lidar-real.yaml
    inputs: { cloud: ground/cloud, truth: ground/truth }
    config: { tolerance: 0.2, range_factor: 0.045, min_size: 5 }
  candidates:
    plugin: person-candidates
    inputs: { clusters: cluster/clusters, ground: ground/labels }
  xz:
    plugin: xz-projection
    inputs: { clusters: candidates/clusters }
    config: { min_points: 5 }
  dataset:
    plugin: vector-dataset
    # candidates keeps every point in place, so the clusterer's truth still lines up.
    inputs: { vectors: xz/vectors, clusters: candidates/clusters, truth: cluster/truth }
    config: { path: out/lidar-vectors-varied.csv, width: 1560 }
