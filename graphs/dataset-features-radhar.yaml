# Real clusters from a second board and room for the classifier: RadHAR train_walk_1 (a
# training file; test_walk_6 and test_boxing_1 are held out) through indoor-real.yaml's
# pipeline. RadHAR has no positions, but it holds one person: the clusters are labelled by
# that person's confirmed track (tracks-truth), points within 0.6 m (x-y) of it are the
# person's, a cluster is labelled by its majority (human 1, else noise −1). So the rows
# hold the person's clusters that the classifier calls Noise, and the room's clutter as
# noise. Drones stay simulated.
#   runtime run graphs/dataset-features-radhar.yaml --speed max   (→ out/features-radhar.csv)
# The scenario name `real-w1-radhar` keeps these rows on the training side of
# tools/train's subject split. The stage settings are indoor-real.yaml's: keep them in step.
name: dataset-features-radhar

scene:
  x: [-4.0, 4.0]
  y: [0.3, 8.0]
  z: [-0.3, 2.8]

nodes:
  source:
    plugin: radar-file
    config: { path: ../shared/data/radar-real/radhar/train_walk_1.txt, sensor: { height: 1.0 } }
  denoise:
    plugin: denoise
    inputs: { cloud: source/cloud }
    config: { clutter_protect_frames: 100, clutter_background_frames: 300 }
  cluster:
    plugin: dynamic-dbscan
    inputs: { cloud: denoise/cloud }
  features:
    plugin: features
    inputs: { clusters: cluster/clusters }
  classify:
    plugin: classify
    inputs: { features: features/features }
    config: { radial_offset: { human: 0.1 } }
  track:
    plugin: tracker
    inputs: { detections: classify/detections }
    config: { q: 3.0, sigma: 0.25, birth_distance: 0.8, merge_speed: 1.0, max_coast_s: 1.5, coast_ratio: 2.0, static_confirm_s: 1.0, confirm_hits: 4, confirm_window: 6, recover_distance: 1.5 }
  truth:
    plugin: tracks-truth
    inputs: { tracks: track/tracks }
    config: { scenario: real-w1-radhar }
  dataset:
    plugin: feature-dataset
    inputs: { features: features/features, clusters: cluster/clusters, truth: truth/truth }
    config: { path: out/features-radhar.csv, label_distance: 0.6, max_pending: 100000 }
