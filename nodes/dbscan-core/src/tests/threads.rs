//! The threaded grid (`dbscan_threads`, `DbscanPool`) against the single-threaded
//! `dbscan`: labels, core flags and cluster counts must be identical at every thread
//! count. Below `THREADS_FROM` the public calls do not use threads, so the parallel
//! path is also driven directly, on small and mid-sized clouds.

use super::grid::cloud;
use crate::dbscan::{Clustering, DbscanParams, dbscan, dbscan_parallel};
use crate::scenes::{blobs, scene};
use crate::{DbscanPool, THREADS_FROM, dbscan_threads};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const THREADS: [usize; 4] = [1, 2, 3, 4];

fn pools() -> Vec<rayon::ThreadPool> {
    THREADS
        .map(|t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .expect("a pool")
        })
        .into()
}

/// `dbscan`'s result, after checking that the parallel path on every pool gives it.
fn same_in_parallel(
    pools: &[rayon::ThreadPool],
    points: &[[f32; 3]],
    p: &DbscanParams,
) -> Clustering {
    let single = dbscan(points, p).expect("valid params");
    for pool in pools {
        let got = pool
            .install(|| dbscan_parallel(points, p))
            .expect("valid params");
        let threads = pool.current_num_threads();
        if got != single {
            let i = (0..points.len())
                .find(|&i| got.labels[i] != single.labels[i] || got.core[i] != single.core[i]);
            panic!(
                "{threads} threads differ ({p:?}, {} points): first at {i:?}, n_clusters {} vs {}",
                points.len(),
                got.n_clusters,
                single.n_clusters
            );
        }
    }
    single
}

fn params(eps: f32, min_pts: usize, z_scale: f32) -> DbscanParams {
    DbscanParams {
        eps,
        min_pts,
        z_scale,
    }
}

#[test]
fn parallel_grid_matches_on_random_clouds() {
    let pools = pools();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut clusters = 0;
    for _ in 0..60 {
        let n = rng.random_range(0..15_000);
        let mut points = cloud(&mut rng, n);
        if n > 0 && rng.random_bool(0.2) {
            let k = rng.random_range(0..n);
            points[k] = [f32::NAN, 0.0, 0.0];
        }
        let p = params(
            rng.random_range(0.02..0.6),
            rng.random_range(1..16),
            [1.0, 0.5, 2.0, rng.random_range(0.2..3.0)][rng.random_range(0..4)],
        );
        clusters += same_in_parallel(&pools, &points, &p).n_clusters;
    }
    assert!(clusters > 500, "weak sets: {clusters} clusters");
}

#[test]
fn parallel_grid_matches_on_the_bench_scenes() {
    let pools = pools();
    let settings = [
        params(0.2, 4, 1.0),
        params(0.1, 1, 1.0),
        params(0.15, 2, 1.0),
        params(0.3, 10, 0.5),
        params(0.2, 4, 2.0),
    ];
    for n in [1_000, 30_000, 250_000] {
        for (name, points) in [("scene", scene(n, 7)), ("blobs", blobs(n, 7))] {
            for p in &settings {
                let got = same_in_parallel(&pools, &points, p);
                assert!(got.n_clusters > 0, "{name}/{n} {p:?}: no cluster");
            }
        }
    }
}

#[test]
fn duplicates_non_finite_points_and_empty_input() {
    let pools = pools();
    let mut points = scene(40_000, 3);
    // Every tenth point twice more, and a few far-off copies of one point.
    let copies: Vec<[f32; 3]> = points.iter().step_by(10).copied().collect();
    points.extend_from_slice(&copies);
    points.extend_from_slice(&copies);
    points.extend(std::iter::repeat_n([50.0, 50.0, 50.0], 500));
    for i in (0..points.len()).step_by(97) {
        points[i][i % 3] = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY][i % 3];
    }
    for p in [
        params(0.2, 4, 1.0),
        params(0.05, 2, 1.0),
        params(0.2, 30, 0.7),
    ] {
        same_in_parallel(&pools, &points, &p);
    }
    assert_eq!(
        same_in_parallel(&pools, &[], &params(0.2, 4, 1.0)),
        Clustering::default()
    );
    let all_nan = vec![[f32::NAN; 3]; 100];
    assert_eq!(
        same_in_parallel(&pools, &all_nan, &params(0.2, 1, 1.0)).n_clusters,
        0
    );
}

#[test]
fn public_calls_match_above_and_below_the_threshold() {
    let p = params(0.2, 4, 1.0);
    for points in [
        scene(THREADS_FROM - 1, 5),
        scene(200_000, 5),
        blobs(300_000, 5),
    ] {
        let single = dbscan(&points, &p).expect("valid params");
        for threads in [0, 1, 2, 3, 4] {
            assert_eq!(dbscan_threads(&points, &p, threads).expect("valid"), single);
            let pool = DbscanPool::new(threads).expect("a pool");
            assert_eq!(pool.dbscan(&points, &p).expect("valid"), single);
        }
    }
    assert_eq!(
        dbscan_threads(&[], &p, 2).expect("valid"),
        Clustering::default()
    );
}

#[test]
fn bad_thread_counts_and_params_are_errors() {
    let err = dbscan_threads(&[], &DbscanParams::default(), 257).expect_err("too many");
    assert!(
        err.contains("config.threads") && err.contains("257"),
        "{err}"
    );
    let err = DbscanPool::new(10_000).err().expect("too many");
    assert!(err.contains("config.threads"), "{err}");
    assert_eq!(DbscanPool::new(1).expect("one").threads(), 1);
    assert_eq!(DbscanPool::new(3).expect("three").threads(), 3);
    let bad = params(-1.0, 4, 1.0);
    let points = scene(THREADS_FROM, 1);
    let err = DbscanPool::new(2)
        .expect("two")
        .dbscan(&points, &bad)
        .expect_err("bad eps");
    assert!(err.contains("config.eps"), "{err}");
}
