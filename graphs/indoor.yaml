# The main indoor radar graph. Node ids are part of the interface (see README):
# source → denoise → cluster → features → classify → track → viewer / log / eval.
# Stages arrive issue by issue; today: the radar scene simulator, a statistics stage
# standing in for `denoise`, a JSON Lines log and a console summary.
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
    plugin: cloud-stats
    inputs:
      cloud: source/cloud

  log:
    plugin: jsonl-sink
    inputs:
      in: denoise/cloud
    config:
      path: out/indoor.jsonl

  summary:
    plugin: summary-sink
    inputs:
      in: denoise/cloud
