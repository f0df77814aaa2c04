# The main indoor radar graph. Node ids are part of the interface (see README):
# source → denoise → cluster → features → classify → track → viewer / log / eval.
# The radar scene simulator, denoise (gate, static clutter, radius outliers),
# Dynamic-DBSCAN and its score against the truth, the ten per-cluster features, the ResNet
# classifier (ONNX, nodes/classify/models), the Kalman tracker and its score against the
# truth, the live viewer (its URL is printed at start), a JSON Lines log of the tracks and
# a console summary.
name: indoor

zenoh:
  # Listen on loopback so that `runtime echo indoor/main/source/cloud` can tap any link.
  listen: [tcp/127.0.0.1:7447]

nodes:
  source:
    plugin: radar-sim
    rate_hz: 20
    config:
      scenario: front-p2-diagonal-up-slow   # a walker with a drone 2 m in front of it
      frames: 200
      seed: 7

  denoise:
    plugin: denoise
    inputs:
      cloud: source/cloud
      truth: source/truth       # re-emitted aligned to the kept points, for `eval`

  cluster:
    plugin: dynamic-dbscan      # or: --set nodes.cluster.plugin=dbscan / hdbscan
    inputs:
      cloud: denoise/cloud

  eval:
    plugin: cluster-eval
    inputs:
      clusters: cluster/clusters
      truth: denoise/truth

  features:
    plugin: features
    inputs:
      clusters: cluster/clusters

  classify:
    plugin: classify            # model: resnet (default) | dnn | lstm | path/to/model.onnx
    inputs:
      features: features/features

  track:
    plugin: tracker
    inputs:
      detections: classify/detections
    config:
      # Tuned on seed 1 of the paper's scenarios (graphs/eval-tracking.yaml; README
      # "Tracking"): walkers turn on the spot, which q = 0.01 cannot follow; walker
      # points lie ~0.1 m in front of the body centre (the radar sees its near side).
      q: 3.0
      radial_offset: { human: 0.1 }

  track-eval:
    plugin: track-eval
    inputs:
      tracks: track/tracks
      truth: source/truth

  viewer:
    plugin: viewer              # http://127.0.0.1:8090/ (loopback only unless allow_remote)
    inputs:
      tracks: track/tracks
      cloud: denoise/cloud
      detections: classify/detections
    config:
      port: 8090

  log:
    plugin: jsonl-sink
    inputs:
      in: track/tracks
    config:
      path: out/indoor.jsonl

  summary:
    plugin: summary-sink
    inputs:
      in: track/tracks
