# Replays an MCAP recording through the indoor stages (graphs/indoor.yaml without the
# simulator). Record one first, e.g. the simulator's output plus the clusters:
#
#   runtime record graphs/indoor.yaml --links source/cloud,source/truth,cluster/clusters -o out/indoor.mcap
#   runtime run graphs/replay-mcap.yaml
#
# Another file: --set nodes.source.config.path=my.mcap. As fast as possible:
# --set nodes.source.config.speed=max (`--speed max` paces only `rate_hz` sources).
# Record the replay to compare: runtime record graphs/replay-mcap.yaml --links all -o out/replayed.mcap
name: replay-mcap

nodes:
  source:
    plugin: mcap-source
    config:
      path: out/indoor.mcap
      speed: recorded            # recorded: the recorded gaps between frames; max: no waiting
      # Only these topics (default: each channel to the port of its schema, e.g. the
      # recorded cluster/clusters to the `clusters` output, wired to nothing here):
      channels: { cloud: source/cloud, truth: source/truth }

  denoise:
    plugin: denoise
    inputs:
      cloud: source/cloud
      truth: source/truth

  cluster:
    plugin: dynamic-dbscan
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
    plugin: classify
    inputs:
      features: features/features

  summary:
    plugin: summary-sink
    inputs:
      in: classify/detections
