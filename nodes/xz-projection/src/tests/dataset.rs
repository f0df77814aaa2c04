use crate::csv::{header, quoted};
use crate::{Dataset, VectorDatasetConfig};
use runtime_sdk::dataset::CsvDataset;
use runtime_sdk::schemas::{
    Class, ClusterVector, ClusterVectors, ClusteredCloud, GroundTruth, Header, Point, TruthObject,
};
use runtime_sdk::testing::assert_mentions;

fn head(seq: u64) -> Header {
    Header {
        seq,
        stamp_ns: seq * 100,
        frame_id: "lidar".into(),
    }
}

fn dataset(width: usize, max_pending: usize) -> Dataset<Vec<u8>> {
    Dataset::new(Vec::new(), "mem.csv".into(), width, max_pending).expect("header written")
}

fn text(d: &Dataset<Vec<u8>>) -> String {
    String::from_utf8(d.writer().clone()).expect("utf-8")
}

/// Cluster 0: two points of human 3 and one floor point; cluster 1: cart 4 alone;
/// cluster 2: two floor points; a noise point.
fn frame(seq: u64) -> (ClusterVectors, ClusteredCloud, GroundTruth) {
    let labels = vec![0, 0, 0, 1, 2, 2, -1];
    let points = (0..labels.len())
        .map(|i| Point {
            x: i as f32,
            y: 0.0,
            z: 0.5,
            v: 0.0,
            power: 9.0,
        })
        .collect();
    let clusters = ClusteredCloud {
        header: head(seq),
        points,
        labels,
        n_clusters: 3,
        eps: 0.3,
    };
    let vector = |cluster_id, a: f32| ClusterVector {
        cluster_id,
        values: vec![a, 0.5],
        ..ClusterVector::default()
    };
    let vectors = ClusterVectors {
        header: head(seq),
        names: "t2".into(),
        width: 2,
        clusters: vec![vector(0, 1.0), vector(1, 0.0), vector(2, 0.25)],
    };
    let object = |id, class| TruthObject {
        id,
        class,
        ..TruthObject::default()
    };
    let objects = vec![object(3, Class::Human), object(4, Class::NonHuman)];
    let truth = GroundTruth {
        header: head(seq),
        scenario: "person-and-cart".into(),
        objects,
        point_labels: vec![3, 3, -1, 4, -1, -1, -1],
    };
    (vectors, clusters, truth)
}

#[test]
fn rows_are_labelled_by_the_majority_object_in_any_arrival_order() {
    assert_eq!(
        header(2),
        "scenario,seq,cluster_id,object_id,label,purity,v0,v1"
    );
    let want = "scenario,seq,cluster_id,object_id,label,purity,v0,v1\n\
                person-and-cart,7,0,3,1,0.6666667,1,0.5\n\
                person-and-cart,7,1,4,0,1,0,0.5\n\
                person-and-cart,7,2,-1,-1,1,0.25,0.5\n";
    let (v, c, t) = frame(7);
    let mut a = dataset(2, 10);
    a.push_vectors(v.clone()).unwrap();
    a.push_clusters(c.clone()).unwrap();
    a.push_truth(t.clone()).unwrap();
    assert_eq!(text(&a), want);
    assert_eq!(
        (a.tally().rows, a.tally().frames, a.tally().balance),
        (3, 1, [1, 1, 1])
    );
    let mut b = dataset(2, 10);
    b.push_truth(t).unwrap();
    b.push_vectors(v).unwrap();
    assert_eq!(b.pending(), 2);
    b.push_clusters(c).unwrap();
    assert_eq!(text(&b), want);
    assert_mentions(&b.summary(), &["label  1 (human):        1"]);
}

#[test]
fn a_wrong_width_or_misaligned_truth_is_an_error_naming_the_seq() {
    let (mut v, c, t) = frame(4);
    v.width = 3;
    let mut d = dataset(2, 10);
    d.push_vectors(v).unwrap();
    d.push_clusters(c.clone()).unwrap();
    let err = d.push_truth(t.clone()).unwrap_err().0;
    assert_mentions(&err, &["seq 4", "width 3", "config.width is 2"]);

    let (mut v, _, _) = frame(5);
    v.clusters[1].values.push(1.0);
    let mut d = dataset(2, 10);
    d.push_vectors(v).unwrap();
    d.push_clusters(ClusteredCloud {
        header: head(5),
        ..c.clone()
    })
    .unwrap();
    let err = d
        .push_truth(GroundTruth {
            header: head(5),
            ..t.clone()
        })
        .unwrap_err()
        .0;
    assert!(err.contains("cluster 1 has 3 values"), "{err}");

    let (v, c, mut t) = frame(6);
    t.point_labels.pop();
    let mut d = dataset(2, 10);
    d.push_vectors(v).unwrap();
    d.push_clusters(c).unwrap();
    let err = d.push_truth(t).unwrap_err().0;
    assert_mentions(&err, &["seq 6", "6 point_labels"]);

    let (mut v, c, t) = frame(8);
    v.clusters[0].cluster_id = 9;
    let mut d = dataset(2, 10);
    d.push_vectors(v).unwrap();
    d.push_clusters(c).unwrap();
    let err = d.push_truth(t).unwrap_err().0;
    assert!(err.contains("cluster 9"), "{err}");
}

#[test]
fn buffers_are_bounded_and_objects_of_other_classes_are_counted() {
    let mut d = dataset(2, 2);
    for seq in 0..5 {
        d.push_vectors(frame(seq).0).unwrap();
    }
    assert_eq!((d.pending(), d.evicted()), (2, 3));
    let (v, c, mut t) = frame(4);
    t.objects[0].class = Class::Unknown;
    d.push_clusters(c).unwrap();
    d.push_truth(t).unwrap();
    drop(v);
    assert_eq!(
        (d.tally().rows, d.tally().unclassed, d.tally().balance),
        (3, 1, [2, 1, 0])
    );
    assert_eq!(quoted("a,b"), "\"a,b\"");
}

#[test]
fn config_is_checked_and_the_file_is_created() {
    let empty = VectorDatasetConfig::default();
    assert!(empty.validate().unwrap_err().starts_with("config.path"));
    let zero = VectorDatasetConfig {
        path: "x.csv".into(),
        width: 0,
        ..VectorDatasetConfig::default()
    };
    assert!(zero.validate().unwrap_err().starts_with("config.width"));
    let dir = std::env::temp_dir().join(format!("xz-dataset-{}", std::process::id()));
    let path = dir.join("sub/v.csv");
    let config = VectorDatasetConfig {
        path: path.display().to_string(),
        width: 3,
        ..VectorDatasetConfig::default()
    };
    let mut d = Dataset::create(&config).unwrap();
    d.finish().unwrap();
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        "scenario,seq,cluster_id,object_id,label,purity,v0,v1,v2\n"
    );
    let blocked = VectorDatasetConfig {
        path: format!("{}/v.csv/inner.csv", dir.join("sub").display()),
        ..config
    };
    let err = Dataset::create(&blocked).err().unwrap().0;
    assert!(err.starts_with("config.path: cannot create"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
