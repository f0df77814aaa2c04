# graphs/indoor.yaml spread over three hosts (deploy/README.md): the radar box runs the
# source and denoise, a compute box the clustering, features, classifier and tracker, a
# laptop the viewer, the log, the evaluations and the summary. Start one process per host,
# in any order (each waits for the others, then the source starts):
#   runtime run graphs/indoor-distributed.yaml --host edge
#   runtime run graphs/indoor-distributed.yaml --host compute
#   runtime run graphs/indoor-distributed.yaml --host viewer
# The endpoints below put all three on one machine (loopback); on real hosts replace the
# addresses, e.g. --set 'hosts.compute.connect=[tcp/10.0.0.2:7447]'. Every process loads
# and checks the whole graph, so every host needs every node library installed.
# The nodes and their configs are those of graphs/indoor.yaml: the output is the same.
name: indoor

hosts:
  edge:
    listen: [tcp/127.0.0.1:7451]
  compute:
    listen: [tcp/127.0.0.1:7452]
    connect: [tcp/127.0.0.1:7451]
  # Peers do not relay for each other: hosts that share links need a direct connection.
  # Zenoh's gossip makes them from the listeners of the hosts one connects to, so
  # connecting to `edge` alone would do; the explicit list does not depend on it.
  viewer:
    listen: [tcp/127.0.0.1:7453]
    connect: [tcp/127.0.0.1:7451, tcp/127.0.0.1:7452]

# Seconds a process waits for the nodes it is linked to on other hosts (or --wait-timeout).
wait_timeout_s: 60

nodes:
  source:
    host: edge
    plugin: radar-sim
    rate_hz: 20
    config:
      scenario: front-p2-diagonal-up-slow   # a walker with a drone 2 m in front of it
      frames: 200
      seed: 7

  denoise:
    host: edge
    plugin: denoise
    inputs:
      cloud: source/cloud
      truth: source/truth       # re-emitted aligned to the kept points, for `eval`

  cluster:
    host: compute
    plugin: dynamic-dbscan      # or: --set nodes.cluster.plugin=dbscan / hdbscan
    inputs:
      cloud: denoise/cloud

  eval:
    host: viewer
    plugin: cluster-eval
    inputs:
      clusters: cluster/clusters
      truth: denoise/truth

  features:
    host: compute
    plugin: features
    inputs:
      clusters: cluster/clusters

  classify:
    host: compute
    plugin: classify            # model: resnet (default) | dnn | lstm | path/to/model.onnx
    inputs:
      features: features/features

  track:
    host: compute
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
    host: viewer
    plugin: track-eval
    inputs:
      tracks: track/tracks
      truth: source/truth

  viewer:
    host: viewer
    plugin: viewer              # http://127.0.0.1:8090/ (loopback only unless allow_remote)
    inputs:
      tracks: track/tracks
      cloud: denoise/cloud
      detections: classify/detections
    config:
      port: 8090

  log:
    host: viewer
    plugin: jsonl-sink
    inputs:
      in: track/tracks
    config:
      path: out/indoor.jsonl

  summary:
    host: viewer
    plugin: summary-sink
    inputs:
      in: track/tracks
