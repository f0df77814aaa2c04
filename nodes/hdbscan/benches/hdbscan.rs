//! `cargo bench -p node-hdbscan -- --warm-up-time 1 --measurement-time 3`
//!
//! A radar-like frame as in node-clustering's benches: two person-sized Gaussian blobs
//! (40 points each, σ 0.15 m across, 0.4 m tall) plus 20 uniform clutter points in a
//! 7 m × 5 m × 3 m box (100 points); and 1 000 points: 5 such blobs of 160 plus 200
//! clutter points. The node's defaults.

use criterion::{Criterion, criterion_group, criterion_main};
use node_hdbscan::{HdbscanParams, hdbscan};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::hint::black_box;

fn frame(seed: u64, centres: &[[f32; 3]], per_blob: usize, clutter: usize) -> Vec<[f32; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (across, tall) = (
        Normal::new(0.0f32, 0.15).expect("σ > 0"),
        Normal::new(0.0f32, 0.4).expect("σ > 0"),
    );
    let mut points = Vec::new();
    for centre in centres {
        for _ in 0..per_blob {
            points.push([
                centre[0] + across.sample(&mut rng),
                centre[1] + across.sample(&mut rng),
                centre[2] + tall.sample(&mut rng),
            ]);
        }
    }
    points.extend((0..clutter).map(|_| [7.0f32, 5.0, 3.0].map(|side| rng.random_range(0.0..side))));
    points
}

fn bench_hdbscan(c: &mut Criterion) {
    let params = HdbscanParams::default();
    let small = frame(11, &[[2.0, 2.0, 1.0], [4.5, 3.0, 1.0]], 40, 20);
    let large = frame(
        12,
        &[
            [1.0, 1.0, 1.0],
            [3.0, 1.5, 1.0],
            [5.5, 1.0, 1.0],
            [2.0, 4.0, 1.0],
            [5.0, 4.0, 1.0],
        ],
        160,
        200,
    );
    for (name, points) in [("hdbscan/100", &small), ("hdbscan/1000", &large)] {
        if let Ok(result) = hdbscan(points, &params) {
            let noise = result.labels.iter().filter(|&&l| l < 0).count();
            eprintln!(
                "{} points: {} clusters, {noise} noise",
                points.len(),
                result.n_clusters
            );
        }
        c.bench_function(name, |b| b.iter(|| hdbscan(black_box(points), &params)));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_hdbscan
}
criterion_main!(benches);
