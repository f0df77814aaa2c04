//! Where the grid starts to beat the pairwise scan and the k-d tree (`dbscan::GRID_FROM`):
//! not a check, a measurement, so ignored by default.
//!
//! `cargo test --release -p dbscan-core --lib crossover -- --ignored --nocapture`

use crate::dbscan::{DbscanParams, Search, dbscan_with};
use crate::scenes;
use std::time::{Duration, Instant};

/// Median time of one run, over as many runs as fit in about 0.3 s (at least 5).
fn median_time(points: &[[f32; 3]], p: &DbscanParams, search: Search) -> Duration {
    median_within(Duration::from_millis(300), || {
        std::hint::black_box(
            dbscan_with(std::hint::black_box(points), p, search).expect("valid params"),
        );
    })
}

#[test]
#[ignore = "a measurement; run with --ignored --nocapture"]
fn crossover() {
    let p = DbscanParams::default();
    println!(
        "| input | points | pairwise µs | k-d tree µs | sparse grid µs | eps/√3 grid µs |\n|---|---:|---:|---:|---:|---:|"
    );
    let radar = |people: usize, per_person: usize, clutter: usize| {
        scenes::radar_frame(&scenes::people(people), per_person, clutter, 12)
    };
    let inputs: Vec<(String, Vec<[f32; 3]>)> =
        [50, 100, 150, 200, 300, 400, 600, 1000, 2000, 10_000]
            .into_iter()
            .map(|n| (format!("scene {n}"), scenes::scene(n, 7)))
            .chain(
                [50, 100, 150, 200, 300, 400, 600, 1000, 2000, 10_000]
                    .map(|n| (format!("blobs {n}"), scenes::blobs(n, 7))),
            )
            .chain(
                [
                    (1, 30, 20),
                    (2, 40, 20),
                    (3, 40, 40),
                    (8, 60, 120),
                    (12, 60, 300),
                ]
                .map(|(k, m, c)| (format!("radar, {k} people"), radar(k, m, c))),
            )
            .collect();
    for (name, points) in inputs {
        let us = |search| median_time(&points, &p, search).as_secs_f64() * 1e6;
        let (brute, tree) = (us(Search::BruteForce), us(Search::KdTree));
        let (sparse, dense) = (us(Search::SparseGrid), us(Search::DenseGrid));
        println!(
            "| {name} | {} | {brute:.1} | {tree:.1} | {sparse:.1} | {dense:.1} |",
            points.len()
        );
    }
}

/// Median of `run` over as many runs as fit in about 0.5 s (at least 5).
fn median_of(run: impl FnMut()) -> Duration {
    median_within(Duration::from_millis(500), run)
}

/// Median of `run` over as many runs as fit in about `budget` (at least 5, at most 10 000).
fn median_within(budget: Duration, mut run: impl FnMut()) -> Duration {
    let mut times = Vec::new();
    let start = Instant::now();
    while times.len() < 5 || (start.elapsed() < budget && times.len() < 10_000) {
        let t0 = Instant::now();
        run();
        times.push(t0.elapsed());
    }
    times.sort();
    times[times.len() / 2]
}

/// Where 2 threads start to beat 1 (`threads::THREADS_FROM`), and what building a pool
/// costs (why `dbscan_threads` keeps its pools).
/// `cargo test --release -p dbscan-core --lib threads_crossover -- --ignored --nocapture`
#[test]
#[ignore = "a measurement; run with --ignored --nocapture"]
fn threads_crossover() {
    let build = median_of(|| {
        std::hint::black_box(
            rayon::ThreadPoolBuilder::new()
                .num_threads(2)
                .build()
                .expect("pool"),
        );
    });
    println!(
        "building a 2-thread pool: {:.1} µs",
        build.as_secs_f64() * 1e6
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    let p = DbscanParams::default();
    println!("| input | points | 1 thread µs | 2 threads µs |\n|---|---:|---:|---:|");
    for n in [5_000, 20_000, 50_000, 100_000, 200_000] {
        for (name, points) in [
            ("scene", scenes::scene(n, 7)),
            ("blobs", scenes::blobs(n, 7)),
        ] {
            let one = median_of(|| {
                std::hint::black_box(dbscan_with(&points, &p, Search::DenseGrid).expect("valid"));
            });
            let two = median_of(|| {
                std::hint::black_box(
                    pool.install(|| crate::dbscan::dbscan_parallel(&points, &p))
                        .expect("valid"),
                );
            });
            let us = |d: Duration| d.as_secs_f64() * 1e6;
            println!("| {name} | {n} | {:.0} | {:.0} |", us(one), us(two));
        }
    }
}
