# The main indoor radar graph. Node ids are part of the interface (see README):
# source → denoise → cluster → features → classify → track → viewer / log / eval.
# Stages arrive issue by issue; today: the radar scene simulator, denoise (gate, static
# clutter, radius outliers), Dynamic-DBSCAN, its score against the truth, the ten
# per-cluster features, the ResNet classifier (ONNX, nodes/classify/models), a JSON Lines
# log of the clustered frames and a console summary of the detections.
name: indoor

zenoh:
  # Listen on loopback so that `runtime echo indoor/source/cloud` can tap any link.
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

  log:
    plugin: jsonl-sink
    inputs:
      in: cluster/clusters
    config:
      path: out/indoor.jsonl

  summary:
    plugin: summary-sink
    inputs:
      in: classify/detections
