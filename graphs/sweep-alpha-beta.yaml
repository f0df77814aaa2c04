# The paper's Fig. 9 on our simulated dataset: for each (alpha, beta) weighting of the
# step-1 eps estimate, plain DBSCAN at that estimate (`step1`: Dynamic-DBSCAN with steps
# 2-4 switched off) next to the full Dynamic-DBSCAN (`full`).
#   runtime sweep graphs/sweep-alpha-beta.yaml
# writes out/sweep-alpha-beta.json and .png; ~7 s per point on 2 cores.
name: sweep-alpha-beta
nodes:
  source:
    plugin: radar-sim
    config: { scenario: paper, frames: 360, seed: 1 }
  step1:
    plugin: dynamic-dbscan
    # No raise, no lowering (no cloud is 100 m tall), no merge: DBSCAN at the estimate.
    config: { max_raise_steps: 0, z_h: 100.0, merge_distance: 0.0 }
    inputs: { cloud: source/cloud }
  full:
    plugin: dynamic-dbscan
    inputs: { cloud: source/cloud }
  eval-step1:
    plugin: cluster-eval
    config: { label: step1, print: false }
    inputs: { clusters: step1/clusters, truth: source/truth }
  eval-full:
    plugin: cluster-eval
    config: { label: full, print: false }
    inputs: { clusters: full/clusters, truth: source/truth }
compare:
  candidates: [step1, full]
sweep:
  metric: accuracy
  json: out/sweep-alpha-beta.json
  chart: out/sweep-alpha-beta.png
  points:
    - { label: "(1,0)", set: { nodes.step1.config.alpha: 1, nodes.step1.config.beta: 0, nodes.full.config.alpha: 1, nodes.full.config.beta: 0 } }
    - { label: "(0,1)", set: { nodes.step1.config.alpha: 0, nodes.step1.config.beta: 1, nodes.full.config.alpha: 0, nodes.full.config.beta: 1 } }
    - { label: "(1,1)", set: { nodes.step1.config.alpha: 1, nodes.step1.config.beta: 1, nodes.full.config.alpha: 1, nodes.full.config.beta: 1 } }
    - { label: "(1,2)", set: { nodes.step1.config.alpha: 1, nodes.step1.config.beta: 2, nodes.full.config.alpha: 1, nodes.full.config.beta: 2 } }
    - { label: "(2,1)", set: { nodes.step1.config.alpha: 2, nodes.step1.config.beta: 1, nodes.full.config.alpha: 2, nodes.full.config.beta: 1 } }
