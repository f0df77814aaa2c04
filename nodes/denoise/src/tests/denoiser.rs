use super::at;
use crate::config::{DenoiseConfig, OutlierMode};
use crate::denoiser::Denoiser;
use runtime_sdk::schemas::{GroundTruth, Header, PointCloud};

fn header(seq: u64) -> Header {
    Header {
        seq,
        stamp_ns: seq * 50_000_000,
        frame_id: "radar".into(),
    }
}

/// Points 0 and 1 are a pair; point 2 (far) and point 3 (NaN) are removed.
fn cloud(seq: u64) -> PointCloud {
    PointCloud {
        header: header(seq),
        points: vec![
            at(0.0, 2.0, 1.0, 1.0),
            at(0.1, 2.0, 1.0, 1.0),
            at(2.5, 7.0, 1.0, 1.0),
            at(f32::NAN, 2.0, 1.0, 1.0),
        ],
    }
}

fn truth(seq: u64) -> GroundTruth {
    GroundTruth {
        header: header(seq),
        scenario: "s".into(),
        objects: Vec::new(),
        point_labels: vec![1, -1, -1, 1],
    }
}

fn denoiser(max_pending: usize) -> Denoiser {
    Denoiser::new(&DenoiseConfig {
        clutter: false,
        outlier: OutlierMode::Radius,
        radius: 0.5,
        min_neighbours: 1,
        max_pending,
        ..DenoiseConfig::default()
    })
}

#[test]
fn the_cloud_goes_out_at_once_with_labels_for_every_input_point() {
    let mut d = denoiser(10);
    let input = cloud(5);
    let out = d.on_cloud(input.clone());
    assert_eq!(
        out.cloud,
        PointCloud {
            header: header(5),
            points: input.points[..2].to_vec()
        }
    );
    assert_eq!(out.labels.header, header(5));
    assert_eq!(out.labels.points.len(), 4);
    assert!(
        out.labels.points[3].x.is_nan(),
        "input points are copied as they came"
    );
    assert_eq!(
        (
            out.labels.labels.as_slice(),
            out.labels.n_clusters,
            out.labels.eps
        ),
        ([0, 0, -1, -1].as_slice(), 1, 0.0)
    );
    let nothing = d.on_cloud(PointCloud {
        header: header(6),
        points: vec![at(f32::NAN, 0.0, 0.0, 0.0)],
    });
    assert_eq!(
        (nothing.labels.labels.as_slice(), nothing.labels.n_clusters),
        ([-1].as_slice(), 0)
    );
    assert!(nothing.cloud.points.is_empty());
}

#[test]
fn truth_after_its_cloud_is_aligned_on_arrival() {
    let mut d = denoiser(10);
    d.on_cloud(cloud(5));
    assert_eq!(d.join(5), Ok(None), "no truth yet");
    let aligned = d.on_truth(truth(5)).expect("matches").expect("cloud known");
    assert_eq!(aligned.point_labels, [1, -1]);
    assert_eq!(aligned.header, header(5));
    assert_eq!(
        d.on_truth(truth(5)),
        Ok(None),
        "a second truth for seq 5 waits for a second cloud"
    );
}

#[test]
fn truth_before_its_cloud_is_aligned_when_the_cloud_comes() {
    let mut d = denoiser(10);
    assert_eq!(d.on_truth(truth(8)), Ok(None));
    assert_eq!(d.on_truth(truth(9)), Ok(None));
    d.on_cloud(cloud(9));
    assert_eq!(
        d.join(9).expect("matches").map(|t| t.point_labels),
        Some(vec![1, -1])
    );
    d.on_cloud(cloud(8));
    assert_eq!(d.join(8).expect("matches").map(|t| t.header.seq), Some(8));
    let t = d.tally();
    assert_eq!(
        (
            t.truth_frames,
            t.object_points,
            t.object_kept,
            t.noise_points,
            t.noise_removed
        ),
        (2, 4, 2, 4, 2)
    );
}

#[test]
fn a_truth_of_another_length_is_an_error_and_both_are_dropped() {
    let mut d = denoiser(10);
    d.on_cloud(cloud(3));
    let short = GroundTruth {
        point_labels: vec![1, 1],
        ..truth(3)
    };
    let err = d.on_truth(short).expect_err("2 labels for 4 points");
    assert!(
        err.0.contains("seq 3") && err.0.contains("2 point_labels") && err.0.contains("4 points"),
        "{err:?}"
    );
    assert_eq!(
        d.on_truth(truth(3)),
        Ok(None),
        "the cloud's mapping is gone"
    );
}

#[test]
fn the_oldest_are_evicted_and_the_summary_says_so() {
    let mut d = denoiser(2);
    assert_eq!(d.summary(), None, "no truth seen: no summary");
    for seq in 0..3 {
        d.on_cloud(cloud(seq));
    }
    assert_eq!(d.on_truth(truth(0)), Ok(None), "cloud 0 was evicted");
    assert!(d.on_truth(truth(2)).expect("matches").is_some());
    for seq in 10..13 {
        d.on_truth(truth(seq)).expect("no cloud yet");
    }
    let summary = d.summary().expect("truth was seen");
    assert!(
        summary.starts_with("denoise: 3 frames, 12 points in, 6 out (50.0 %)."),
        "{summary}"
    );
    assert!(
        summary.contains(
            "1 matched frames: 50.0 % of 2 noise points removed, 50.0 % of 2 object points kept"
        ),
        "{summary}"
    );
    assert!(
        summary.contains(
            "1 clouds and 2 truths evicted (max_pending 2), 1 clouds and 2 truths still waiting"
        ),
        "{summary}"
    );
}
