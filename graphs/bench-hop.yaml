# One hop, node → Zenoh → node, in one process: used by `runtime bench`.
name: bench-hop
nodes:
  source:
    plugin: bench-source
    config: { messages: 20000, size: 20000 }
  sink:
    plugin: null-sink
    inputs: { in: source/cloud }
