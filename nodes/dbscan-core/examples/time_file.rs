//! Times `dbscan` (eps 0.2, min_pts 4) on point files written by bench/clustering-peers
//! (`target/peers-data/*.f32`: little-endian f32 x, y, z per point); for profiling.
//!
//! `cargo run --release -p dbscan-core --example time_file -- [--seconds S]
//! [--paths grid,sparse-grid,dense-grid,pairwise,kd-tree] FILE...`: with `--paths`, each
//! named path in turn (interleaved, so that all see the same load), else `dbscan` itself.

use dbscan_core::{DbscanParams, dbscan, dbscan_on_path};
use std::time::{Duration, Instant};

/// CPU time of this thread so far: unlike wall time, not inflated while other
/// processes hold the core (a shared machine).
fn thread_cpu_time() -> Duration {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid clock id and a valid out-pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

fn main() {
    let mut seconds = 1.0f64;
    let mut paths = None;
    let mut files = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--paths" {
            paths = args.next();
        } else if a == "--seconds" {
            seconds = args
                .next()
                .and_then(|s| s.parse().ok())
                .expect("--seconds S");
        } else {
            files.push(a);
        }
    }
    let params = DbscanParams::default();
    for file in files {
        let bytes = std::fs::read(&file).expect("readable file");
        let points: Vec<[f32; 3]> = bytes
            .chunks_exact(12)
            .map(|b| {
                std::array::from_fn(|d| f32::from_le_bytes(b[4 * d..4 * d + 4].try_into().unwrap()))
            })
            .collect();
        let modes: Vec<Option<String>> = match &paths {
            Some(paths) => paths.split(',').map(|s| Some(s.to_string())).collect(),
            None => vec![None],
        };
        let mut times = vec![Vec::new(); modes.len()];
        let mut cpu = vec![Vec::new(); modes.len()];
        let start = Instant::now();
        while times[0].len() < 5 || start.elapsed() < Duration::from_secs_f64(seconds) {
            for ((mode, times), cpu) in modes.iter().zip(times.iter_mut()).zip(cpu.iter_mut()) {
                let c0 = thread_cpu_time();
                let t0 = Instant::now();
                let result = std::hint::black_box(match mode {
                    Some(path) => dbscan_on_path(std::hint::black_box(&points), &params, path),
                    None => dbscan(std::hint::black_box(&points), &params),
                });
                times.push(t0.elapsed());
                cpu.push(thread_cpu_time() - c0);
                drop(result);
            }
        }
        let r = dbscan(&points, &params).expect("valid");
        for ((mode, times), cpu) in modes.iter().zip(times.iter_mut()).zip(cpu.iter_mut()) {
            times.sort();
            cpu.sort();
            println!(
                "{file} [{}]: {} points, {} clusters: CPU median {:.4} ms; wall median {:.4} ms, min {:.4} ms ({} runs)",
                mode.as_deref().unwrap_or("default"),
                points.len(),
                r.n_clusters,
                cpu[cpu.len() / 2].as_secs_f64() * 1e3,
                times[times.len() / 2].as_secs_f64() * 1e3,
                times[0].as_secs_f64() * 1e3,
                times.len()
            );
        }
    }
}
