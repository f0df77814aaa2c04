# LiDAR person detection and tracking (the mobile-robot Velodyne VLP-16 work): a simulated
# VLP-16 scan of a room → voxel grid → RANSAC ground removal → background subtraction →
# Euclidean clustering → 52 × 30 XZ-projection images of person-sized clusters → the
# 400-hidden-unit classifier (ONNX) → Kalman tracker of the people → live viewer + tracks.
#
#   runtime run graphs/lidar.yaml                      # simulated scene, viewer on http://127.0.0.1:8091/
#   runtime run graphs/lidar.yaml --set nodes.source.plugin=lidar-file \
#       --set nodes.source.config.path=../shared/data/velodyne_vlp16.pcap \
#       --set nodes.cluster.inputs.cloud=ground/cloud  # a user's .pcap, KITTI .bin folder or .pcd;
#                                                      # the last line skips background subtraction
#                                                      # (a moving robot has no fixed background)
#
# Scores on every simulated scenario: graphs/eval-lidar.yaml.
name: lidar

zenoh:
  listen: [tcp/127.0.0.1:7448]    # `runtime echo lidar/main/track/tracks --connect tcp/127.0.0.1:7448`

nodes:
  source:
    plugin: lidar-sim               # or lidar-file (config.path), velodyne-pcap, kitti-bin, pcd
    rate_hz: 10
    config: { scenario: person-and-cart, frames: 200, seed: 2 }

  voxel:
    plugin: denoise                 # only its voxel stage: the others are radar filters
    inputs: { cloud: source/cloud }
    config: { gate: false, clutter: false, outlier: none, voxel_leaf: 0.08 }

  ground:
    plugin: ground-ransac           # plane within 10° of horizontal, inliers ≤ 0.15 m removed
    inputs: { cloud: voxel/cloud }

  background:
    plugin: background-subtract     # the first 10 scans are the background (no output meanwhile)
    inputs: { cloud: ground/cloud }

  cluster:
    plugin: euclidean-cluster       # its defaults: tolerance 0.3 m, min_size 10 (what mlp was trained on);
    inputs: { cloud: background/cloud }   # or --set nodes.cluster.plugin=region-growing

  xz:
    plugin: xz-projection           # person-sized clusters → 1,560-value images
    inputs: { clusters: cluster/clusters }

  classify:
    plugin: classify-vectors        # nodes/classify/models/mlp.onnx: human / non-human
    inputs: { vectors: xz/vectors }
    config: { model: mlp }

  track:
    plugin: tracker                 # constant velocity (x, y, vx, vy); people only
    inputs: { detections: classify/detections }
    config:
      classes: [Human]
      area: [-3.0, 17.0, -6.0, 6.0] # the simulated room in the sensor frame
      dt: 0.1
      q: 1.0
      association: hungarian       # or greedy: the LiDAR report's nearest centroid

  viewer:
    plugin: viewer
    inputs: { tracks: track/tracks, cloud: background/cloud, detections: classify/detections }
    config: { port: 8091, area: [-3.0, 17.0, -6.0, 6.0] }

  log:
    plugin: jsonl-sink
    inputs: { in: track/tracks }
    config: { path: out/lidar-tracks.jsonl }

  summary:
    plugin: summary-sink
    inputs: { in: track/tracks }
