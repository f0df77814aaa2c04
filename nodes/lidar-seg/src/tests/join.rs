use crate::join::{TruthJoin, align};
use runtime_sdk::schemas::{GroundTruth, Header};

fn truth(seq: u64, labels: &[i32]) -> GroundTruth {
    GroundTruth {
        header: Header {
            seq,
            ..Header::default()
        },
        scenario: "s".into(),
        point_labels: labels.to_vec(),
        ..GroundTruth::default()
    }
}

#[test]
fn labels_of_kept_points_stay_in_order() {
    let aligned = align(&[true, false, true, false], &truth(1, &[4, 5, 6, 7])).unwrap();
    assert_eq!(
        (aligned.point_labels, aligned.scenario.as_str()),
        (vec![4, 6], "s")
    );
}

#[test]
fn truth_before_or_after_its_cloud_is_joined_once() {
    let mut join = TruthJoin::new(4);
    assert_eq!(join.on_truth(truth(1, &[1, 2])), Ok(None));
    assert_eq!(
        join.on_cloud(1, vec![false, true])
            .unwrap()
            .unwrap()
            .point_labels,
        [2]
    );
    assert_eq!(join.on_cloud(2, vec![true]), Ok(None));
    assert_eq!(
        join.on_truth(truth(2, &[9])).unwrap().unwrap().point_labels,
        [9]
    );
    // Both forgotten: a repeated truth waits for a new cloud.
    assert_eq!(join.on_truth(truth(2, &[9])), Ok(None));
}

#[test]
fn a_mismatching_truth_is_an_error_naming_the_seq_and_the_oldest_are_evicted() {
    let mut join = TruthJoin::new(2);
    join.on_cloud(7, vec![true; 6]).unwrap();
    assert_eq!(
        join.on_truth(truth(7, &[1; 5])),
        Err("truth for seq 7 has 5 point_labels but its cloud has 6 points".into())
    );
    for seq in 10..13 {
        join.on_cloud(seq, vec![true]).unwrap();
    }
    assert_eq!(
        join.on_truth(truth(10, &[1])),
        Ok(None),
        "seq 10 was evicted"
    );
    assert!(
        join.unmatched()
            .starts_with("unmatched: 1 clouds and 0 truths evicted (max_pending 2)"),
        "{}",
        join.unmatched()
    );
}
