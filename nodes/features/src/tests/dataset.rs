use super::{cloud, line_cloud, object, pt, truth};
use crate::csv::{Row, header, header_of, line, quoted};
use crate::{Dataset, FeatureDataset, FeatureDatasetConfig, Features};
use runtime_sdk::dataset::CsvDataset;
use runtime_sdk::prelude::*;
use runtime_sdk::schemas::FeatureSet;
use runtime_sdk::testing::assert_mentions;

const HEADER: &str = "scenario,seq,stamp_ns,cluster_id,object_id,label,purity,center_x,center_y,center_z,\
extent_x,extent_y,extent_z,mean_power,mean_velocity,n_points,velocity_spread";

fn dataset(max_pending: usize) -> Dataset<Vec<u8>> {
    Dataset::new(Vec::new(), "mem.csv".into(), max_pending).expect("header written")
}

fn text(d: &Dataset<Vec<u8>>) -> String {
    String::from_utf8(d.writer().clone()).expect("utf-8")
}

/// A frame of two human points and one clutter point in cluster 0, a drone point alone
/// in cluster 1, and a clutter point as noise.
fn frame(seq: u64) -> (ClusterFeatures, ClusteredCloud, GroundTruth) {
    let clusters = line_cloud(seq, &[0, 0, 0, 1, -1]);
    let features = Features::compute(&clusters).expect("features");
    let objects = vec![object(3, Class::Human), object(4, Class::Drone)];
    (features, clusters, truth(seq, &[3, 3, -1, 4, -1], objects))
}

#[test]
fn header_and_rows_in_the_documented_format() {
    assert_eq!(header(), HEADER);
    let mut d = dataset(10);
    let (f, c, t) = frame(7);
    d.push_features(f).unwrap();
    d.push_clusters(c).unwrap();
    d.push_truth(t).unwrap();
    // Cluster 0: x 0, 1, 2 → centre 1, extent 2; 2 of 3 points from human 3.
    let want = format!(
        "{HEADER}\nwalk,7,700,0,3,1,0.6666667,1,0,0,2,0,0,10,1,3,0\nwalk,7,700,1,4,0,1,3,0,0,0,0,0,10,1,1,0\n"
    );
    assert_eq!(text(&d), want);
    assert_eq!(
        (d.tally().rows, d.tally().frames, d.tally().balance),
        (2, 1, [0, 1, 1])
    );
}

#[test]
fn floats_are_shortest_round_trip_and_scenarios_quoted() {
    let values = [
        0.1,
        -2.5,
        1e-7,
        3e9,
        0.0,
        1.0,
        123.456,
        -0.3,
        42.0,
        f32::MIN_POSITIVE,
    ];
    let row = Row {
        scenario: "a,b",
        seq: 1,
        stamp_ns: 2,
        cluster_id: 3,
        object_id: -1,
        label: -1,
        purity: 0.75,
        values: &values,
    };
    let l = line(&row);
    assert!(
        l.starts_with(
            "\"a,b\",1,2,3,-1,-1,0.75,0.1,-2.5,0.0000001,3000000000,0,1,123.456,-0.3,42,"
        ),
        "{l}"
    );
    let last: f32 = l.rsplit(',').next().unwrap().parse().unwrap();
    assert_eq!(last, f32::MIN_POSITIVE);
    assert_eq!(quoted("say \"hi\""), "\"say \"\"hi\"\"\"");
    assert_eq!(quoted("plain-name"), "plain-name");
}

#[test]
fn joins_in_any_arrival_order() {
    let mut d = dataset(10);
    let (f1, c1, t1) = frame(1);
    let (f2, c2, t2) = frame(2);
    let (f3, c3, t3) = frame(3);
    d.push_truth(t2).unwrap();
    d.push_features(f1).unwrap();
    d.push_clusters(c2).unwrap();
    d.push_clusters(c1).unwrap();
    d.push_clusters(c3).unwrap();
    assert_eq!((d.tally().frames, d.pending()), (0, 5));
    d.push_truth(t1).unwrap();
    d.push_features(f3).unwrap();
    d.push_features(f2).unwrap();
    assert_eq!((d.tally().frames, d.tally().rows, d.pending()), (2, 4, 2));
    d.push_truth(t3).unwrap();
    assert_eq!((d.tally().frames, d.pending(), d.evicted()), (3, 0, 0));
    let written = text(&d);
    let seqs: Vec<&str> = written
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(seqs, ["1", "1", "2", "2", "3", "3"]);
}

#[test]
fn buffers_are_bounded_and_evictions_counted() {
    let mut d = dataset(2);
    for seq in 0..5 {
        d.push_features(frame(seq).0).unwrap();
    }
    assert_eq!((d.pending(), d.evicted()), (2, 3));
    // A later message of the same seq replaces the earlier one: counted too.
    d.push_features(frame(4).0).unwrap();
    assert_eq!(d.evicted(), 4);
    // The oldest went: seq 0 no longer completes, seq 4 does.
    let (_, c0, t0) = frame(0);
    d.push_clusters(c0).unwrap();
    d.push_truth(t0).unwrap();
    assert_eq!(d.tally().frames, 0);
    let (_, c4, t4) = frame(4);
    d.push_clusters(c4).unwrap();
    d.push_truth(t4).unwrap();
    assert_eq!(d.tally().frames, 1);
    let summary = d.finish().unwrap();
    assert!(
        summary.contains("evicted: 4, unmatched at end: 3"),
        "{summary}"
    );
}

#[test]
fn point_count_mismatch_is_an_error_naming_seq_and_lengths() {
    let mut d = dataset(10);
    let (f, c, mut t) = frame(5);
    t.point_labels.pop();
    d.push_features(f).unwrap();
    d.push_truth(t).unwrap();
    let err = d.push_clusters(c).expect_err("mismatch").to_string();
    assert_mentions(&err, &["seq 5", "5 points", "4 point_labels"]);
}

#[test]
fn features_of_a_cluster_the_clusters_lack_are_an_error() {
    let mut d = dataset(10);
    let (mut f, c, t) = frame(6);
    f.clusters[1].cluster_id = 8;
    d.push_clusters(c).unwrap();
    d.push_truth(t).unwrap();
    let err = d.push_features(f).expect_err("unknown cluster").to_string();
    assert_mentions(&err, &["seq 6", "cluster 8"]);
}

#[test]
fn objects_of_other_classes_are_written_as_noise_and_counted() {
    let mut d = dataset(10);
    let c = cloud(1, vec![pt(0.0, 0.0, 0.0, 0.0, 1.0)], &[0]);
    d.push_features(Features::compute(&c).unwrap()).unwrap();
    d.push_clusters(c).unwrap();
    d.push_truth(truth(1, &[2], vec![object(2, Class::NonHuman)]))
        .unwrap();
    assert_eq!((d.tally().balance, d.tally().unclassed), ([1, 0, 0], 1));
    assert!(text(&d).ends_with("\nwalk,1,100,0,2,-1,1,0,0,0,0,0,0,1,0,1,0\n"));
    assert!(
        d.summary()
            .contains("1 rows of objects that are neither drone nor human")
    );
}

#[test]
fn file_is_created_with_parent_dirs_and_complete_after_finish() {
    let dir = std::env::temp_dir().join(format!("feature-dataset-test-{}", std::process::id()));
    let path = dir.join("a/b/features.csv");
    let config = FeatureDatasetConfig {
        path: path.display().to_string(),
        ..Default::default()
    };
    let mut d = Dataset::create(&config).expect("created");
    let (f, c, t) = frame(1);
    d.push_features(f).unwrap();
    d.push_clusters(c).unwrap();
    d.push_truth(t).unwrap();
    let summary = d.finish().unwrap();
    assert!(summary.contains("2 rows from 1 frames"), "{summary}");
    assert!(
        summary.contains("label  0 (drone):        1 ( 50.0 %)"),
        "{summary}"
    );
    let written = std::fs::read_to_string(&path).unwrap();
    assert_eq!(written.lines().count(), 3);
    // A file where a directory is needed: the error names the key and the path.
    let blocked = path.join("nested.csv");
    let config = FeatureDatasetConfig {
        path: blocked.display().to_string(),
        ..Default::default()
    };
    let err = FeatureDataset::new(config)
        .err()
        .expect("unwritable")
        .to_string();
    assert_mentions(&err, &["config.path", &blocked.display().to_string()]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sink that refuses every write.
struct Broken;
impl std::io::Write for Broken {
    fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
        Err(std::io::Error::other("disk full"))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Err(std::io::Error::other("disk full"))
    }
}

#[test]
fn write_errors_name_the_output() {
    let mut d = Dataset::new(Broken, "out/x.csv".into(), 1).unwrap();
    let (f, c, t) = frame(1);
    d.push_features(f).unwrap();
    d.push_clusters(c).unwrap();
    let err = d.push_truth(t).expect_err("header fails").to_string();
    assert_mentions(&err, &["out/x.csv", "disk full"]);
    let err = Dataset::new(Broken, "out/y.csv".into(), 1)
        .unwrap()
        .finish()
        .expect_err("header fails")
        .to_string();
    assert_mentions(&err, &["out/y.csv", "disk full"]);
}

#[test]
fn the_header_names_the_frames_feature_set_and_a_change_of_set_is_an_error() {
    let mut d = dataset(10);
    let clusters = line_cloud(1, &[0, 0, 0, 1, -1]);
    let objects = vec![object(3, Class::Human), object(4, Class::Drone)];
    d.push_features(Features::compute_set(&clusters, FeatureSet::Robust).unwrap())
        .unwrap();
    d.push_clusters(clusters).unwrap();
    d.push_truth(truth(1, &[3, 3, -1, 4, -1], objects)).unwrap();
    assert!(
        text(&d).starts_with(&format!("{}\n", header_of(FeatureSet::Robust))),
        "{}",
        text(&d)
    );
    assert!(header_of(FeatureSet::Robust).ends_with("range_xy,height_above_lowest,extent_z,spread_major,spread_minor,spread_z,power_rank,mean_speed,n_points,velocity_spread"));
    let (f, c, t) = frame(2);
    d.push_features(f).unwrap();
    d.push_clusters(c).unwrap();
    let err = d.push_truth(t).expect_err("paper after robust").to_string();
    assert_mentions(&err, &["seq 2", "`paper` set", "`robust` set"]);
    // A stream without frames still leaves a valid (paper) header.
    let mut empty = dataset(10);
    empty.finish().unwrap();
    assert_eq!(text(&empty), format!("{HEADER}\n"));
}

#[test]
fn config_defaults_validation_and_docs() {
    let c: FeatureDatasetConfig = serde_json::from_str(r#"{"path": "out/f.csv"}"#).unwrap();
    assert_eq!(c.max_pending, 1000);
    assert!(FeatureDataset::validate(&c).is_ok());
    assert!(serde_json::from_str::<FeatureDatasetConfig>(r#"{"paht": "x"}"#).is_err());
    let err = FeatureDataset::validate(&FeatureDatasetConfig::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("config.path"), "{err}");
    let zero = FeatureDatasetConfig {
        max_pending: 0,
        ..c
    };
    assert!(
        FeatureDataset::validate(&zero)
            .unwrap_err()
            .to_string()
            .contains("config.max_pending")
    );
    let documented: Vec<&str> = FeatureDataset::config_docs().iter().map(|d| d.0).collect();
    assert_eq!(documented, ["path", "max_pending", "label_distance"]);
}

#[test]
fn truth_without_point_labels_labels_points_by_the_nearest_object() {
    // Points at x = 0..4 (y 0); a Kinect-style truth: one human at x = 0.5, no point
    // labels. Within 0.6 m: points 0 and 1 → cluster 0 is the human's; cluster 1 (x 3) is noise.
    let mut d = dataset(10);
    let clusters = line_cloud(3, &[0, 0, -1, 1, -1]);
    let features = Features::compute(&clusters).expect("features");
    let mut person = object(9, Class::Human);
    person.position = [0.5, 0.0, 1.0];
    d.push_features(features).unwrap();
    d.push_clusters(clusters).unwrap();
    d.push_truth(truth(3, &[], vec![person])).unwrap();
    let rows: Vec<String> = text(&d).lines().skip(1).map(str::to_string).collect();
    assert_eq!(rows.len(), 2, "{rows:?}");
    assert!(rows[0].starts_with("walk,3,300,0,9,1,1,"), "{}", rows[0]);
    assert!(rows[1].starts_with("walk,3,300,1,-1,-1,1,"), "{}", rows[1]);
    let bad = FeatureDatasetConfig {
        path: "x.csv".into(),
        label_distance: 0.0,
        ..Default::default()
    };
    assert_eq!(
        bad.check().unwrap_err().0,
        "config.label_distance: must be a distance > 0 m, got 0"
    );
}
