# The labelled feature dataset for the classifier: the paper's 210 scenarios × 360
# simulated frames → denoise → Dynamic-DBSCAN → per-cluster features, each cluster
# labelled by its majority truth object (drone 0, human 1, noise −1), as CSV.
#   runtime run graphs/dataset-features.yaml --speed max   (→ out/features.csv, out/features-raw.csv)
# `--set nodes.source.config.scenario=all` adds the 10 multi-object scenes.
name: dataset-features
nodes:
  source:
    plugin: radar-sim
    config: { scenario: paper, frames: 360, seed: 1, progress: true }
    # Domain randomisation (nodes/radar-sim/README.md "Domain randomisation"): one radar
    # per scenario, drawn from these ranges by (seed, scenario). Replacing the config above
    # with this block gives graphs/dataset-features-randomized.yaml (its outputs are
    # out/features-rand.csv and out/features-rand-raw.csv there):
    #   config:
    #     scenario: paper
    #     frames: 360
    #     seed: 3
    #     progress: true
    #     log_randomization: true       # one line per scenario: the radar it was drawn
    #     randomize:                    # null / absent = off: today's frames exactly
    #       height: [0.5, 2.5]          # m above the floor (uniform)
    #       pitch_deg: [-15, 15]        # boresight tilt, + up (uniform)
    #       power_scale: [0.7, 1.3]     # dB_out = dB · scale + offset (log-uniform)
    #       power_offset: [-8, 8]       # dB (uniform)
    #       density: [0.3, 3.0]         # × scattering centres per object (log-uniform)
    #       angle_noise: [0.5, 3.0]     # × angle noise (log-uniform)
    #       clutter: [0.2, 4.0]         # × clutter_per_frame and static reflectors (log-uniform)
    #       multipath: [0.2, 4.0]       # × floor / wall ghost probabilities (log-uniform)
    #       height_error: [-0.3, 0.3]   # m added to every z: a wrongly declared height (uniform)
  denoise:
    plugin: denoise
    inputs: { cloud: source/cloud, truth: source/truth }   # truth re-emitted aligned to the kept points
  cluster:
    plugin: dynamic-dbscan
    inputs: { cloud: denoise/cloud }
  features:
    plugin: features
    inputs: { clusters: cluster/clusters }
  dataset:
    plugin: feature-dataset
    inputs: { features: features/features, clusters: cluster/clusters, truth: denoise/truth }
    config: { path: out/features.csv }
  # Hard negatives for the noise class: denoise + Dynamic-DBSCAN leave almost no clutter
  # clusters (≈70 of 88 k), too few to learn or to score "noise" on. A deliberately
  # over-segmenting DBSCAN (min_pts 2) on the raw cloud turns clutter pairs into clusters
  # (≈7 k); `train --noise-from out/features-raw.csv` adds only their noise rows.
  cluster-raw:
    plugin: dbscan
    inputs: { cloud: source/cloud }
    config: { eps: 0.4, min_pts: 2 }
  features-raw:
    plugin: features
    inputs: { clusters: cluster-raw/clusters }
  dataset-raw:
    plugin: feature-dataset
    inputs: { features: features-raw/features, clusters: cluster-raw/clusters, truth: source/truth }
    config: { path: out/features-raw.csv }
