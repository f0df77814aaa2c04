//! `cargo bench -p node-clustering -- --warm-up-time 1 --measurement-time 3`
//!
//! Random indoor-like scenes: a few person-sized Gaussian blobs plus 20 % uniform
//! clutter in a 7 m × 5 m × 3 m box; eps 0.2, min_pts 4 (the node's defaults).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use node_clustering::{DbscanParams, dbscan};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::hint::black_box;

const BOX: [f32; 3] = [7.0, 5.0, 3.0];
const BLOBS: usize = 5;
const NOISE_FRACTION: f64 = 0.2;

fn scene(n: usize, seed: u64) -> Vec<[f32; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let centres: Vec<[f32; 3]> = (0..BLOBS).map(|_| BOX.map(|side| rng.random_range(0.5..side - 0.5))).collect();
    // Roughly a person: 0.25 m across, 0.5 m tall (1 σ).
    let (across, tall) = (Normal::new(0.0f32, 0.25).expect("σ > 0"), Normal::new(0.0f32, 0.5).expect("σ > 0"));
    (0..n)
        .map(|i| {
            if rng.random_bool(NOISE_FRACTION) {
                BOX.map(|side| rng.random_range(0.0..side))
            } else {
                let c = centres[i % BLOBS];
                [c[0] + across.sample(&mut rng), c[1] + across.sample(&mut rng), c[2] + tall.sample(&mut rng)]
            }
        })
        .collect()
}

fn bench_dbscan(c: &mut Criterion) {
    let params = DbscanParams { eps: 0.2, min_pts: 4, z_scale: 1.0 };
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
