# Scores graphs/indoor-real.yaml's pipeline on every shared real recording
# (../shared/data/radar-real/, README beside it), one table per recording and evaluator,
# JSON in out/eval-real/:
#   runtime run graphs/eval-real.yaml --speed max
# MARS (Kinect torso as truth, through the same sensor block): detection-eval (frames with
# exactly one Human detection within 0.5 m of the torso, error) on classify's detections
# (`-detections`) and on the tracker's, where a Noise cluster an established track stands
# on carries the track's class (`-labelled`, tracker `take_noise`), and track-eval (MOTA,
# IDF1, id switches, error). RadHAR (one person, no positions): count-eval (frames with exactly one
# Human track, Human ids, Drone tracks, coverage) and detection-count-eval (frames with
# exactly one Human detection, fewer, more), on classify's and on the tracker's detections. MARS subject 1 and RadHAR train_walk_1
# are the files tuning and training may use; subject 3, test_walk_6 and test_boxing_1 are
# held out. The pipeline stages' settings are indoor-real.yaml's (anchors below): keep the
# two in step.
name: eval-real

# Same room as indoor-real.yaml.
scene:
  x: [-4.0, 4.0]
  y: [0.3, 8.0]
  z: [-0.3, 2.8]

nodes:

  # ---- mars1: mars/subject1_radar_data_test.csv (train)
  mars1-source:
    plugin: radar-file
    config: &mars1 { path: ../shared/data/radar-real/mars/subject1_radar_data_test.csv, sensor: &sensor { height: 1.0 } }
  mars1-truth:
    plugin: kinect-truth
    config: { path: ../shared/data/radar-real/mars/subject1_kinect_data_test.csv, radar: *mars1, scenario: mars1 }
  mars1-denoise: { plugin: denoise, inputs: { cloud: mars1-source/cloud }, config: &denoise { clutter_protect_frames: 100, clutter_background_frames: 300 } }
  mars1-cluster: { plugin: dynamic-dbscan, inputs: { cloud: mars1-denoise/cloud } }
  mars1-features: { plugin: features, inputs: { clusters: mars1-cluster/clusters } }
  mars1-classify: { plugin: classify, inputs: { features: mars1-features/features }, config: &classify { radial_offset: { human: 0.1 } } }
  mars1-track:
    plugin: tracker
    inputs: { detections: mars1-classify/detections }
    config: &track { q: 3.0, sigma: 0.25, birth_distance: 0.8, merge_speed: 1.0, max_coast_s: 1.5, coast_ratio: 2.0, static_confirm_s: 1.0, confirm_hits: 4, confirm_window: 6, recover_distance: 1.5 }
  mars1-detections:
    plugin: detection-eval
    inputs: { detections: mars1-classify/detections, truth: mars1-truth/truth }
    config: { label: "mars1 (train): Human detections vs the Kinect torso", gate: 0.5, max_pending: 100000, report: out/eval-real/mars1-detections.json }
  mars1-labelled:
    plugin: detection-eval
    inputs: { detections: mars1-track/detections, truth: mars1-truth/truth }
    config: { label: "mars1 (train): Human detections with the track's label vs the Kinect torso", gate: 0.5, max_pending: 100000, report: out/eval-real/mars1-labelled.json }
  mars1-tracks:
    plugin: track-eval
    inputs: { tracks: mars1-track/tracks, truth: mars1-truth/truth }
    config: { label: "mars1 (train): tracks vs the Kinect torso", class: Human, rows: scenario, max_pending: 100000, report: out/eval-real/mars1-tracks.json }
  mars1-count:
    plugin: count-eval
    inputs: { tracks: mars1-track/tracks }
    config: { label: "mars1 (train): one person", people: 1, report: out/eval-real/mars1-count.json }

  # ---- mars3: mars/subject3_radar_data_test.csv (held out)
  mars3-source:
    plugin: radar-file
    config: &mars3 { path: ../shared/data/radar-real/mars/subject3_radar_data_test.csv, sensor: *sensor }
  mars3-truth:
    plugin: kinect-truth
    config: { path: ../shared/data/radar-real/mars/subject3_kinect_data_test.csv, radar: *mars3, scenario: mars3 }
  mars3-denoise: { plugin: denoise, inputs: { cloud: mars3-source/cloud }, config: *denoise }
  mars3-cluster: { plugin: dynamic-dbscan, inputs: { cloud: mars3-denoise/cloud } }
  mars3-features: { plugin: features, inputs: { clusters: mars3-cluster/clusters } }
  mars3-classify: { plugin: classify, inputs: { features: mars3-features/features }, config: *classify }
  mars3-track:
    plugin: tracker
    inputs: { detections: mars3-classify/detections }
    config: *track
  mars3-detections:
    plugin: detection-eval
    inputs: { detections: mars3-classify/detections, truth: mars3-truth/truth }
    config: { label: "mars3 (held out): Human detections vs the Kinect torso", gate: 0.5, max_pending: 100000, report: out/eval-real/mars3-detections.json }
  mars3-labelled:
    plugin: detection-eval
    inputs: { detections: mars3-track/detections, truth: mars3-truth/truth }
    config: { label: "mars3 (held out): Human detections with the track's label vs the Kinect torso", gate: 0.5, max_pending: 100000, report: out/eval-real/mars3-labelled.json }
  mars3-tracks:
    plugin: track-eval
    inputs: { tracks: mars3-track/tracks, truth: mars3-truth/truth }
    config: { label: "mars3 (held out): tracks vs the Kinect torso", class: Human, rows: scenario, max_pending: 100000, report: out/eval-real/mars3-tracks.json }
  mars3-count:
    plugin: count-eval
    inputs: { tracks: mars3-track/tracks }
    config: { label: "mars3 (held out): one person", people: 1, report: out/eval-real/mars3-count.json }

  # ---- walk1: radhar/train_walk_1.txt (train)
  walk1-source:
    plugin: radar-file
    config: { path: ../shared/data/radar-real/radhar/train_walk_1.txt, sensor: *sensor }
  walk1-denoise: { plugin: denoise, inputs: { cloud: walk1-source/cloud }, config: *denoise }
  walk1-cluster: { plugin: dynamic-dbscan, inputs: { cloud: walk1-denoise/cloud } }
  walk1-features: { plugin: features, inputs: { clusters: walk1-cluster/clusters } }
  walk1-classify: { plugin: classify, inputs: { features: walk1-features/features }, config: *classify }
  walk1-track:
    plugin: tracker
    inputs: { detections: walk1-classify/detections }
    config: *track
  walk1-count:
    plugin: count-eval
    inputs: { tracks: walk1-track/tracks }
    config: { label: "walk1 (train): one person", people: 1, report: out/eval-real/walk1-count.json }
  walk1-detection-count:
    plugin: detection-count-eval
    inputs: { detections: walk1-classify/detections }
    config: { label: "walk1 (train): one person, classify's Human detections", people: 1, report: out/eval-real/walk1-detection-count.json }
  walk1-labelled-count:
    plugin: detection-count-eval
    inputs: { detections: walk1-track/detections }
    config: { label: "walk1 (train): one person, Human detections with the track's label", people: 1, report: out/eval-real/walk1-labelled-count.json }

  # ---- walk6: radhar/test_walk_6.txt (held out)
  walk6-source:
    plugin: radar-file
    config: { path: ../shared/data/radar-real/radhar/test_walk_6.txt, sensor: *sensor }
  walk6-denoise: { plugin: denoise, inputs: { cloud: walk6-source/cloud }, config: *denoise }
  walk6-cluster: { plugin: dynamic-dbscan, inputs: { cloud: walk6-denoise/cloud } }
  walk6-features: { plugin: features, inputs: { clusters: walk6-cluster/clusters } }
  walk6-classify: { plugin: classify, inputs: { features: walk6-features/features }, config: *classify }
  walk6-track:
    plugin: tracker
    inputs: { detections: walk6-classify/detections }
    config: *track
  walk6-count:
    plugin: count-eval
    inputs: { tracks: walk6-track/tracks }
    config: { label: "walk6 (held out): one person", people: 1, report: out/eval-real/walk6-count.json }
  walk6-detection-count:
    plugin: detection-count-eval
    inputs: { detections: walk6-classify/detections }
    config: { label: "walk6 (held out): one person, classify's Human detections", people: 1, report: out/eval-real/walk6-detection-count.json }
  walk6-labelled-count:
    plugin: detection-count-eval
    inputs: { detections: walk6-track/detections }
    config: { label: "walk6 (held out): one person, Human detections with the track's label", people: 1, report: out/eval-real/walk6-labelled-count.json }

  # ---- boxing1: radhar/test_boxing_1.txt (held out)
  boxing1-source:
    plugin: radar-file
    config: { path: ../shared/data/radar-real/radhar/test_boxing_1.txt, sensor: *sensor }
  boxing1-denoise: { plugin: denoise, inputs: { cloud: boxing1-source/cloud }, config: *denoise }
  boxing1-cluster: { plugin: dynamic-dbscan, inputs: { cloud: boxing1-denoise/cloud } }
  boxing1-features: { plugin: features, inputs: { clusters: boxing1-cluster/clusters } }
  boxing1-classify: { plugin: classify, inputs: { features: boxing1-features/features }, config: *classify }
  boxing1-track:
    plugin: tracker
    inputs: { detections: boxing1-classify/detections }
    config: *track
  boxing1-count:
    plugin: count-eval
    inputs: { tracks: boxing1-track/tracks }
    config: { label: "boxing1 (held out): one person", people: 1, report: out/eval-real/boxing1-count.json }
  boxing1-detection-count:
    plugin: detection-count-eval
    inputs: { detections: boxing1-classify/detections }
    config: { label: "boxing1 (held out): one person, classify's Human detections", people: 1, report: out/eval-real/boxing1-detection-count.json }
  boxing1-labelled-count:
    plugin: detection-count-eval
    inputs: { detections: boxing1-track/detections }
    config: { label: "boxing1 (held out): one person, Human detections with the track's label", people: 1, report: out/eval-real/boxing1-labelled-count.json }
