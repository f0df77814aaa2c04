//! `cargo bench -p node-clustering --bench dynamic_dbscan -- --warm-up-time 1 --measurement-time 3`
//!
//! One radar-like frame: 100 points, two person-sized Gaussian blobs (40 points each,
//! σ 0.15 m across, 0.4 m tall) plus 20 uniform clutter points in a 7 m × 5 m × 3 m box;
//! the node's defaults ([`node_clustering::scenes::radar_frame`]).

use criterion::{Criterion, criterion_group, criterion_main};
use node_clustering::dynamic::estimate::estimate;
use node_clustering::scenes::{TWO_PEOPLE, radar_frame};
use node_clustering::{DbscanParams, DynamicDbscanParams, dbscan, dynamic_dbscan};
use std::hint::black_box;

fn bench_dynamic_dbscan(c: &mut Criterion) {
    let params = DynamicDbscanParams::default();
    let points = radar_frame(&TWO_PEOPLE, 40, 20, 11);
    if let Ok(result) = dynamic_dbscan(&points, &params) {
        let noise = result.labels.iter().filter(|&&l| l < 0).count();
        eprintln!(
            "100 points: {} clusters, {noise} noise, eps {:.3}, {:?}",
            result.n_clusters, result.eps, result.trace
        );
    }
    c.bench_function("dynamic-dbscan/100", |b| {
        b.iter(|| dynamic_dbscan(black_box(&points), &params))
    });
    // Its parts: step 1 alone, and one of the DBSCAN runs steps 2–3 repeat.
    c.bench_function("dynamic-dbscan/100/step-1", |b| {
        b.iter(|| estimate(black_box(&points), &params))
    });
    let one_run = DbscanParams {
        eps: 0.2,
        min_pts: params.min_pts,
        z_scale: params.z_scale,
    };
    c.bench_function("dynamic-dbscan/100/one-dbscan-run", |b| {
        b.iter(|| dbscan(black_box(&points), &one_run))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_dynamic_dbscan
}
criterion_main!(benches);
