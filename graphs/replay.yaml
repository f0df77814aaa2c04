# Replays a JSON Lines recording (e.g. out/dataset.jsonl from graphs/dataset.yaml) through
# the indoor stages. Another file: --set nodes.source.config.path=my-recording.jsonl
name: replay
nodes:
  source:
    plugin: jsonl-source
    rate_hz: 20
    config: { path: out/dataset.jsonl }
  denoise:
    plugin: cloud-stats
    inputs: { cloud: source/cloud }
  summary:
    plugin: summary-sink
    inputs: { in: denoise/cloud }
