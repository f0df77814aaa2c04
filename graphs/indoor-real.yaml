# The indoor pipeline for a real recording or a live radar: no simulator, no truth-fed
# node. Node ids as in indoor.yaml (source, denoise, cluster, features, classify, track,
# viewer, log, summary).
#
#   runtime run graphs/indoor-real.yaml --set nodes.source.config.path=F     # any recording
#   runtime run graphs/indoor-real.yaml --set nodes.source.plugin=ti-mmwave \
#       --set nodes.source.config.cli_port=/dev/ttyUSB0 --set nodes.source.config.data_port=/dev/ttyUSB1 \
#       --set nodes.source.config.cfg=my-board.cfg                           # a TI board on USB
#
# `radar-file` picks the reader from the file: TI mmWave demo CSV export, `rostopic echo`
# text of a ti_mmwave_rospkg point topic, or one of our JSON Lines recordings. Describe
# your sensor in `nodes.source.config.sensor` (README "Real sensors"): its height above
# the floor, tilt, axes and power units; the room in `scene` below.
name: indoor-real

zenoh:
  listen: [tcp/127.0.0.1:7447]

# The space people can be in, in the pipeline frame (x right, y forward from the sensor,
# z up from the floor; metres). Read by denoise (its gate), the tracker (its area) and the
# viewer (what it draws). A room up to 8 m wide and 8 m deep in front of the sensor.
scene:
  x: [-4.0, 4.0]
  y: [0.3, 8.0]
  z: [-0.3, 2.8]

nodes:
  source:
    plugin: radar-file
    config:
      path: ../shared/data/radar-real/mars/subject3_radar_data_test.csv
      sensor:
        # Height of the radar above the floor (m). Not stated for the shared recordings;
        # 1.0 m puts the MARS subjects' Kinect feet on the floor. Measure yours.
        height: 1.0

  denoise:
    plugin: denoise
    inputs:
      cloud: source/cloud
    config:
      # A person who stops is not furniture: cells near a moving point in the last 100
      # frames (3–10 s at real frame rates) are not static clutter.
      clutter_protect_frames: 100
      # A fixed reflector a walker passes is still clutter: cells found static away from
      # movers stay static for 300 frames (10–30 s), also when their points come back.
      clutter_background_frames: 300

  cluster:
    plugin: dynamic-dbscan
    inputs:
      cloud: denoise/cloud

  features:
    plugin: features
    inputs:
      clusters: cluster/clusters

  classify:
    plugin: classify
    inputs:
      features: features/features
    config:
      # A detection reports the body's centre, 0.1 m behind the near side the radar sees
      # (radar-sim: 0.107 m; tracker README). Here and not in the tracker, so the logged
      # detections are positions too: MARS subject 1's mean error 23.0 -> 20.6 cm.
      radial_offset: { human: 0.1 }

  track:
    plugin: tracker
    inputs:
      detections: classify/detections
    config:
      # A real radar's cluster centres jump by tens of cm between frames (an arm, a leg, a
      # ghost) and one person often gives two clusters: a wider measurement noise, no new
      # track within 0.8 m of an updated one, duplicates merged (tests/scenarios/real_radar.rs
      # `real_radar`). Tuned on MARS subject 1 and RadHAR train_walk_1 only.
      q: 3.0
      sigma: 0.25
      birth_distance: 0.8
      merge_speed: 1.0
      # Real radars lose a person for a second or more (RadHAR train_walk_1's walker gives
      # no point at all for up to 2 s): a confirmed track coasts 1.5 s without a detection,
      # in seconds so that a 10 fps and a 30 fps board behave alike (chosen on
      # train_walk_1: coverage 80.6 % with 15 frames, 100 % with 1.5 s).
      max_coast_s: 1.5
      # A track coasts at most twice as long as it was detected, and is confirmed by 4
      # detections in 6 frames: a reflector classed Human for a few frames no longer holds
      # a false track for 1.5 s. Chosen on train_walk_1 as the setting that raises
      # one-track frames for both feature sets (paper 84.1 → 97.0 %, ids 3 → 2, coverage
      # 100 %; robust 75.0 → 76.7 %); the sweep is in nodes/tracker/README.md.
      coast_ratio: 2.0
      # Standing evidence must last 1 s before a track is confirmed: a reflector classed
      # Human for 7 frames at 4.8 m gave train_walk_1 its second id (nodes/tracker/README.md).
      static_confirm_s: 1.0
      confirm_hits: 4
      confirm_window: 6
      # A lost walker found again within 3 s (recover_time) and 1.5 m keeps their id: RadHAR
      # train_walk_1's walker reappears 1–1.5 m from where it was lost (1.25–3 m: the same).
      recover_distance: 1.5

  viewer:
    plugin: viewer              # http://127.0.0.1:8090/
    inputs:
      tracks: track/tracks
      cloud: denoise/cloud
      # The tracker's view: a Noise cluster a track stands on shows the track's class.
      detections: track/detections
    config:
      port: 8090

  log:
    plugin: jsonl-sink
    inputs:
      in: track/tracks
    config:
      path: out/indoor-real.jsonl

  summary:
    plugin: summary-sink
    inputs:
      in: track/tracks
