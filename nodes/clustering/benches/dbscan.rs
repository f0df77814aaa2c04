//! `cargo bench -p node-clustering -- --warm-up-time 1 --measurement-time 3`
//!
//! Random indoor-like scenes ([`node_clustering::scenes::scene`]): a few person-sized
//! Gaussian blobs plus 20 % uniform clutter in a 7 m × 5 m × 3 m box; eps 0.2, min_pts 4
//! (the node's defaults).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use node_clustering::scenes::scene;
use node_clustering::{DbscanParams, dbscan};
use std::hint::black_box;

fn bench_dbscan(c: &mut Criterion) {
    let params = DbscanParams {
        eps: 0.2,
        min_pts: 4,
        z_scale: 1.0,
    };
    let mut group = c.benchmark_group("dbscan");
    for n in [1_000, 10_000, 100_000] {
        let points = scene(n, 7);
        if let Ok(result) = dbscan(&points, &params) {
            let noise = result.labels.iter().filter(|&&l| l < 0).count();
            eprintln!("{n} points: {} clusters, {noise} noise", result.n_clusters);
        }
        group.bench_with_input(BenchmarkId::from_parameter(n), &points, |b, points| {
            b.iter(|| dbscan(black_box(points), &params))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench_dbscan
}
criterion_main!(benches);
