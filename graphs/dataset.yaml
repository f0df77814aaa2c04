# The full simulated dataset: the paper's 210 scenarios × 360 frames (75,600 frames, the
# paper has 74,548) written as a JSON Lines recording with per-point truth.
#   runtime run graphs/dataset.yaml --speed max
# `--set nodes.source.config.scenario=all` adds the 10 multi-object scenes.
name: dataset
nodes:
  source:
    plugin: radar-sim
    config: { scenario: paper, frames: 360, seed: 1, progress: true }
  record:
    plugin: recording-sink
    inputs: { cloud: source/cloud, truth: source/truth }
    config: { path: out/dataset.jsonl }
