//! `cargo bench -p node-clustering --bench dbscan -- --warm-up-time 1 --measurement-time 3`
//!
//! Two families of seeded clouds, eps 0.2, min_pts 4 (the node's defaults), from 1 000
//! to 1 000 000 points:
//! - `dbscan/N`: indoor-like scenes ([`node_clustering::scenes::scene`]): five
//!   person-sized Gaussian blobs plus 20 % uniform clutter in a 7 m × 5 m × 3 m box —
//!   blobs that get denser with N (at 1 000 000 points, thousands of neighbours each);
//! - `dbscan_blobs/N`: [`node_clustering::scenes::blobs`]: σ 8 cm blobs of about 100
//!   points plus 10 % noise in a 20 m cube, the same density at every N.
//!
//! Beside each family's single-thread rows, `…/2_threads/N` at 100 000 and 1 000 000
//! points: the same call on a 2-thread [`DbscanPool`] (built once, outside the timing).
//!
//! 10 samples per size (criterion's minimum), so the 1 000 000-point runs stay short.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use node_clustering::scenes::{blobs, scene};
use node_clustering::{DbscanParams, DbscanPool, dbscan};
use std::hint::black_box;

const SIZES: [usize; 4] = [1_000, 10_000, 100_000, 1_000_000];

/// Sizes with a 2-thread row too.
const THREADED_SIZES: [usize; 2] = [100_000, 1_000_000];

fn bench_family(c: &mut Criterion, name: &str, cloud: fn(usize, u64) -> Vec<[f32; 3]>) {
    let params = DbscanParams {
        eps: 0.2,
        min_pts: 4,
        z_scale: 1.0,
    };
    let pool = DbscanPool::new(2).expect("a 2-thread pool");
    let mut group = c.benchmark_group(name);
    for n in SIZES {
        let points = cloud(n, 7);
        if let Ok(result) = dbscan(&points, &params) {
            let noise = result.labels.iter().filter(|&&l| l < 0).count();
            eprintln!("{name}/{n}: {} clusters, {noise} noise", result.n_clusters);
        }
        group.bench_with_input(BenchmarkId::from_parameter(n), &points, |b, points| {
            b.iter(|| dbscan(black_box(points), &params))
        });
        if THREADED_SIZES.contains(&n) {
            let id = BenchmarkId::new("2_threads", n);
            group.bench_with_input(id, &points, |b, points| {
                b.iter(|| pool.dbscan(black_box(points), &params))
            });
        }
    }
    group.finish();
}

fn bench_dbscan(c: &mut Criterion) {
    bench_family(c, "dbscan", scene);
    bench_family(c, "dbscan_blobs", blobs);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench_dbscan
}
criterion_main!(benches);
