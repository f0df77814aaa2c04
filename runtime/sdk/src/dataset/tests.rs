use super::*;
use crate::truth::tests::empty_frame;
use schemas::{ClusterFeatures, Point};

#[test]
fn a_labelled_csv_joins_writes_rows_counts_labels_and_flushes() {
    let mut out: LabelledCsv<ClusterFeatures, Vec<u8>> =
        LabelledCsv::new(Vec::new(), "mem.csv".into(), 4, ["noise", "drone", "human"]);
    out.line("a,b").unwrap();
    let (truth, items, clusters) = empty_frame(3);
    assert!(out.push_truth(truth).is_none());
    assert!(out.push_items(items).is_none());
    let frame = out.push_clusters(clusters).expect("whole");
    assert_eq!((frame.clusters.header.seq, out.pending()), (3, 0));
    out.row(Some(1), |label| format!("x,{label}")).unwrap();
    out.row(None, |label| format!("y,{label}")).unwrap();
    assert_eq!(
        (out.tally.rows, out.tally.balance, out.tally.unclassed),
        (2, [1, 0, 1], 1),
        "an unclassed row is written as noise and counted"
    );
    assert_eq!(String::from_utf8_lossy(out.writer()), "a,b\nx,1\ny,-1\n");
    let summary = out.finish().unwrap();
    assert!(
        summary.starts_with("mem.csv: 2 rows from 0 frames\n"),
        "{summary}"
    );
    assert!(
        summary.contains("evicted: 0, unmatched at end: 0"),
        "{summary}"
    );
    assert_eq!((out.name(), out.evicted()), ("mem.csv", 0));
}

#[test]
fn write_errors_name_the_output() {
    struct Broken;
    impl Write for Broken {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk full"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Err(std::io::Error::other("disk full"))
        }
    }
    let mut out: LabelledCsv<ClusterFeatures, Broken> =
        LabelledCsv::new(Broken, "out/x.csv".into(), 1, ["noise", "a", "b"]);
    let err = out.line("h").unwrap_err().to_string();
    assert!(err.contains("cannot write out/x.csv: disk full"), "{err}");
    let err = out.finish().unwrap_err().to_string();
    assert!(err.contains("cannot write out/x.csv"), "{err}");
}

#[test]
fn a_created_file_gets_its_parent_folders_and_a_bad_path_names_the_key() {
    let dir = std::env::temp_dir().join(format!("sdk-dataset-{}", std::process::id()));
    let path = dir.join("a/b/out.csv");
    let mut w = create_file(path.to_str().unwrap()).expect("created");
    w.write_all(b"x\n").unwrap();
    drop(w);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "x\n");
    // A file where a folder must be.
    let err = create_file(path.join("c.csv").to_str().unwrap())
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("config.path: cannot create "), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn frames_must_align_and_name_their_clusters() {
    let clusters = ClusteredCloud {
        points: vec![Point::default(); 2],
        labels: vec![0],
        ..Default::default()
    };
    let err = check_aligned(5, &clusters, 2, "x/truth")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("seq 5: clusters message has 1 labels for 2 points"),
        "{err}"
    );
    let clusters = ClusteredCloud {
        labels: vec![0, 0],
        ..clusters
    };
    assert!(check_aligned(5, &clusters, 2, "x/truth").is_ok());
    let err = check_aligned(5, &clusters, 3, "x/truth")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("clusters have 2 points but truth has 3 point_labels")
            && err.contains("e.g. x/truth"),
        "{err}"
    );
    let majority = crate::truth::majorities(&clusters, &[4, 4], |_| true);
    assert_eq!(
        majority_of(&majority, 5, "features", 0).unwrap().object_id,
        4
    );
    let err = majority_of(&majority, 5, "vectors", 9)
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "seq 5: vectors name cluster 9 which has no finite point in the clusters message"
    );
}

#[test]
fn quoting_only_where_needed() {
    assert_eq!(quoted("plain"), "plain");
    assert_eq!(quoted("a,b"), "\"a,b\"");
    assert_eq!(quoted("say \"hi\""), "\"say \"\"hi\"\"\"");
}
