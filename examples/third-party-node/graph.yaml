# Runs the third-party node inside a graph. `build:` builds it when the library is missing.
name: third-party
nodes:
  source:
    plugin: cloud-source
    config: { frames: 20 }
  gate:
    plugin: power-gate
    path: target/release/libpower_gate.so
    build: cargo build --release
    config: { min_power: 20.0 }
    inputs: { cloud: source/cloud }
  log:
    plugin: jsonl-sink
    config: { path: out/gated.jsonl }
    inputs: { in: gate/cloud }
