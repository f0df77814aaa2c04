# Real human clusters for the classifier: MARS subject 1 (a training file; subject 3 is
# held out) through indoor-real.yaml's pipeline, each cluster labelled by the Kinect torso
# (kinect-truth): points within 0.6 m (x-y) of it are the person's, a cluster is labelled by
# its majority (human 1, else noise −1). Drones stay simulated.
#   runtime run graphs/dataset-features-real.yaml --speed max   (→ out/features-real.csv)
# The scenario name `real-w1-mars1` keeps these rows on the training side of
# tools/train's subject split.
name: dataset-features-real
scene:
  x: [-4.0, 4.0]
  y: [0.3, 8.0]
  z: [-0.3, 2.8]
nodes:
  source:
    plugin: radar-file
    config: &radar { path: ../shared/data/radar-real/mars/subject1_radar_data_test.csv, sensor: { height: 1.0 } }
  truth:
    plugin: kinect-truth
    config: { path: ../shared/data/radar-real/mars/subject1_kinect_data_test.csv, radar: *radar, scenario: real-w1-mars1 }
  denoise:
    plugin: denoise
    inputs: { cloud: source/cloud }
    config: { clutter_protect_frames: 100 }
  cluster:
    plugin: dynamic-dbscan
    inputs: { cloud: denoise/cloud }
  features:
    plugin: features
    inputs: { clusters: cluster/clusters }
  dataset:
    plugin: feature-dataset
    inputs: { features: features/features, clusters: cluster/clusters, truth: truth/truth }
    config: { path: out/features-real.csv, label_distance: 0.6, max_pending: 100000 }
