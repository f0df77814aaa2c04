//! DBSCAN side by side: `node_clustering::dbscan` vs Open3D, scikit-learn,
//! petal-clustering and linfa-clustering, on identical inputs, with the labels
//! cross-checked.
//!
//! `bash bench/clustering-peers/run.sh` (sets up the Python venv, builds, runs this).
//! Direct use: `clustering-peers [--python PY] [--budget SECONDS] [--min-points N] [--max-points N]
//! [--skip-over SECONDS]`.
//!
//! For each input (module `inputs`; all on the 2⁻⁸ m grid, so that every
//! implementation's distance arithmetic is exact near eps; see `scenes::snap_to_grid`):
//! write the points as little-endian f32 for Python (which converts them to f64
//! exactly), run every implementation once (warm-up; its labels are checked), then time
//! rounds in which each implementation runs a block, in an order rotated every round, so
//! that all of them see the same load on a shared machine (a block: an untimed call,
//! then back-to-back timed calls filling about 50 ms; or one timed call where one takes
//! longer): at least 3 rounds, then until `--budget` seconds (default 2) per
//! implementation have passed. Only the clustering call is inside the clock
//! (std::time::Instant around it; Python: time.perf_counter around the call, in a worker
//! that stays up, so neither Python's start nor the pipe is timed). Medians are reported.
//!
//! A peer is skipped on an input when its median on the previous, smaller input of the
//! same family, scaled linearly to this size, exceeds `--skip-over` seconds (default 30);
//! the tables say so. Linear scaling is optimistic for peers that grow faster.
//!
//! What is asserted (any failure: a message naming input, implementation and points, and
//! exit status 1 after the tables):
//! - scikit-learn (every variant): the same labels as ours, number for number (hence the
//!   same partition and noise), and the same core points.
//! - Open3D (1 thread and all threads; it reports no core points): identical labels, or
//!   else the same noise, the same partition of our core points and every other
//!   differing point in a cluster with one of our core points within eps (reported as a
//!   count of border differences). It expands clusters from seeds in index order like
//!   scikit-learn, so identical labels are expected.
//! - linfa-clustering: the same noise points, the same partition of our core points, and
//!   every other clustered point in a cluster having one of our core points within eps
//!   (a border point may legitimately go to another adjacent cluster; how many did is
//!   reported). Its algorithm visits clusters in seed order like scikit-learn, so 0 is
//!   expected.
//! - petal-clustering: the same, against our labels with clusters of fewer than min_pts
//!   points turned into noise (petal discards those; `cluster.len() >= min_samples` in
//!   its `fit`); how many points that affected is reported. petal and Open3D count
//!   neighbours at distance `< eps` (ours and scikit-learn `≤ eps`): on the grid with
//!   eps 0.2 no pair is within 1.7·10⁻⁵ m of eps, so that cannot matter here.

mod checks;
mod inputs;
mod tables;
mod worker;

use linfa::ParamGuard;
use linfa::traits::Transformer;
use node_clustering::{DbscanParams, NOISE, dbscan};
use petal_clustering::Fit;
use petal_neighbors::distance::Euclidean;
use std::collections::HashMap;
use std::hint::black_box;
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};
use worker::Worker;

const EPS: f32 = 0.2;
const MIN_PTS: usize = 4;
/// Timed rounds per input: at least this many, then until the budget is spent…
const MIN_ROUNDS: usize = 3;
/// …or this many.
const MAX_ROUNDS: usize = 1_000;
/// A round gives each implementation about this long (or one call, if that is longer).
const BLOCK: Duration = Duration::from_millis(50);

#[derive(Clone, Copy)]
pub struct Timing {
    pub median_ms: f64,
    pub repeats: usize,
}

/// One implementation's result on one input: column name, timing (`None`: skipped), and
/// agreement (or failure).
pub struct Cell {
    pub column: String,
    pub timing: Option<Timing>,
    pub verdict: Result<String, String>,
}

pub struct Row {
    pub name: String,
    pub points: usize,
    pub clusters: usize,
    pub noise: usize,
    pub cells: Vec<Cell>,
}

fn median_ms(times: &mut [Duration]) -> f64 {
    times.sort();
    let n = times.len();
    let median = if n % 2 == 1 { times[n / 2] } else { (times[n / 2 - 1] + times[n / 2]) / 2 };
    median.as_secs_f64() * 1e3
}

/// One timed call of `f`: only the call is inside the clock, dropping its result is not.
fn time_once<T>(f: impl FnOnce() -> T) -> Duration {
    let t0 = Instant::now();
    let result = black_box(f());
    let elapsed = t0.elapsed();
    drop(result);
    elapsed
}

fn read_bytes(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

fn read_labels(prefix: &str) -> Result<Vec<i32>, String> {
    let bytes = read_bytes(Path::new(&format!("{prefix}.labels.i32")))?;
    Ok(bytes.chunks_exact(4).map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect())
}

fn read_core(prefix: &str) -> Result<Vec<bool>, String> {
    Ok(read_bytes(Path::new(&format!("{prefix}.core.u8")))?.iter().map(|&b| b != 0).collect())
}

struct Args {
    python: String,
    budget: Duration,
    min_points: usize,
    max_points: usize,
    skip_over: Duration,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args { python: "python3".into(), budget: Duration::from_secs(2), min_points: 0, max_points: usize::MAX, skip_over: Duration::from_secs(30) };
    let seconds = |flag: &str, v: String| -> Result<Duration, String> {
        let s: f64 = v.parse().map_err(|e| format!("{flag}: {e}"))?;
        Duration::try_from_secs_f64(s).map_err(|e| format!("{flag}: {e}"))
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{a} needs a value"));
        match a.as_str() {
            "--python" => args.python = value()?,
            "--budget" => args.budget = seconds("--budget", value()?)?,
            "--skip-over" => args.skip_over = seconds("--skip-over", value()?)?,
            "--min-points" => args.min_points = value()?.parse().map_err(|e| format!("--min-points: {e}"))?,
            "--max-points" => args.max_points = value()?.parse().map_err(|e| format!("--max-points: {e}"))?,
            "-h" | "--help" => {
                return Err("usage: clustering-peers [--python PY] [--budget SECONDS per implementation and input, default 2] \
                            [--min-points N] [--max-points N] [--skip-over SECONDS expected per call, default 30]"
                    .into());
            }
            other => return Err(format!("unknown argument {other} (see --help)")),
        }
    }
    Ok(args)
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("clustering-peers: {e}");
            ExitCode::from(2)
        }
    }
}

/// What is timed in a round: one of our Rust closures, or a worker's variant.
enum Timed<'a> {
    Rust(Box<dyn FnMut() -> Duration + 'a>),
    Worker(usize, String),
}

/// A Rust peer's warm-up call with its label check.
type LabelCheck<'a> = Box<dyn Fn() -> Result<String, String> + 'a>;

/// Which Python library a worker runs (how its labels are checked).
#[derive(Clone, Copy, PartialEq)]
enum Library {
    Sklearn,
    Open3d,
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg").map_or_else(|_| "unknown".into(), |s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
}

fn run(args: &Args) -> Result<bool, String> {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let data_dir = here.join("target/peers-data");
    std::fs::create_dir_all(&data_dir).map_err(|e| format!("{}: {e}", data_dir.display()))?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut workers: Vec<(Library, Worker)> = vec![(Library::Sklearn, Worker::start(&args.python, &here.join("sklearn_dbscan.py"), &[])?)];
    let mut thread_counts = vec![1];
    if cores > 1 {
        thread_counts.push(cores);
    }
    for threads in thread_counts {
        let threads = threads.to_string();
        match Worker::start(&args.python, &here.join("open3d_dbscan.py"), &[("OMP_NUM_THREADS", &threads)]) {
            Ok(w) => workers.push((Library::Open3d, w)),
            Err(e) => eprintln!("Open3D ({threads} threads) left out: {e}"),
        }
    }
    // Column order: Open3D first (the main comparison), then scikit-learn, then the Rust peers.
    workers.sort_by_key(|(library, _)| *library != Library::Open3d);
    let params = DbscanParams { eps: EPS, min_pts: MIN_PTS, z_scale: 1.0 };
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().map_err(|e| e.to_string())?;
    let threads = rayon::current_num_threads();
    let load_before = load_average();
    // Per column: (family, points, median ms) of the last input it ran on.
    let mut last: HashMap<String, (&'static str, usize, f64)> = HashMap::new();
    let mut rows = Vec::new();

    for input in inputs::inputs(args.min_points, args.max_points) {
        let points = &input.points;
        let n = points.len();
        let label = format!("{} ({n} points)", input.name);
        let stem = data_dir.join(input.name.replace([' ', ',', '.'], "_"));
        let data = stem.with_extension("f32");
        let bytes: Vec<u8> = points.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
        std::fs::write(&data, bytes).map_err(|e| format!("{}: {e}", data.display()))?;
        for (_, w) in &mut workers {
            w.ask(&format!("load {} {EPS} {MIN_PTS}", data.display()))?;
        }
        let expected_seconds =
            |column: &str| last.get(column).filter(|(family, _, _)| *family == input.family).map(|&(_, m, ms)| ms / 1e3 * n as f64 / m as f64);
        let skip = |column: &str| expected_seconds(column).filter(|&s| s > args.skip_over.as_secs_f64());

        eprintln!("[{label}] warm-up and label checks");
        let ours = dbscan(points, &params)?;
        let noise = ours.labels.iter().filter(|&&l| l == NOISE).count();
        let flat: Vec<f32> = points.iter().flatten().copied().collect();
        let array = ndarray::Array2::from_shape_vec((n, 3), flat.clone()).map_err(|e| e.to_string())?;
        let array16 = ndarray16::Array2::from_shape_vec((n, 3), flat).map_err(|e| e.to_string())?;
        let petal = || petal_clustering::Dbscan::new(EPS, MIN_PTS, Euclidean::default()).fit(&array, None);
        let linfa_params = linfa_clustering::Dbscan::params(MIN_PTS).tolerance(EPS).check().map_err(|e| e.to_string())?;
        let linfa = || linfa_params.transform(&array16);
        let (expected_petal, dropped) = checks::without_small_clusters(&ours.labels, MIN_PTS);
        let petal_verdict = |(clusters, _noise): (HashMap<usize, Vec<usize>>, Vec<usize>)| {
            let mut labels = vec![NOISE; n];
            for (id, members) in clusters {
                for i in members {
                    labels[i] = id as i32;
                }
            }
            checks::up_to_borders(points, &expected_petal, &ours.core, &labels, EPS)
                .map(|b| format!("{b} border points differ; {dropped} points of clusters < min_pts dropped, as petal does"))
        };

        // (column, verdict if skipped or already known, what to time)
        let mut columns: Vec<(String, Result<String, String>, Option<Timed>)> = Vec::new();
        let ours_timed = Timed::Rust(Box::new(|| time_once(|| dbscan(black_box(points), &params))));
        columns.push(("ours".into(), Ok(format!("{} clusters", ours.n_clusters)), Some(ours_timed)));
        for (k, (library, w)) in workers.iter_mut().enumerate() {
            for variant in w.variants.clone() {
                let column = match library {
                    Library::Open3d => format!("Open3D {}", variant.replace("-threads", " thr")),
                    Library::Sklearn => format!("sklearn {variant}"),
                };
                if let Some(s) = skip(&column) {
                    columns.push((column, Ok(format!("skipped: about {s:.0} s per call expected")), None));
                    continue;
                }
                let prefix = format!("{}.{variant}", stem.display());
                w.ask(&format!("labels {variant} {prefix}"))?;
                let labels = read_labels(&prefix)?;
                let verdict = match library {
                    Library::Sklearn => {
                        checks::exact(points, &ours, &labels, &read_core(&prefix)?).map(|()| "identical labels and core points".into())
                    }
                    Library::Open3d => checks::open3d(points, &ours, &labels, EPS),
                };
                columns.push((column, verdict, Some(Timed::Worker(k, variant))));
            }
        }
        let rust_peers: [(String, LabelCheck, Timed); 3] = [
            (
                "petal 1 thr".into(),
                Box::new(|| petal_verdict(one_thread.install(petal))),
                Timed::Rust(Box::new(|| time_once(|| one_thread.install(petal)))),
            ),
            (format!("petal {threads} thr"), Box::new(|| petal_verdict(petal())), Timed::Rust(Box::new(|| time_once(petal)))),
            (
                "linfa".into(),
                Box::new(|| {
                    let labels: Vec<i32> = linfa().iter().map(|l| l.map_or(NOISE, |c| c as i32)).collect();
                    checks::up_to_borders(points, &ours.labels, &ours.core, &labels, EPS).map(|b| format!("{b} border points differ"))
                }),
                Timed::Rust(Box::new(|| time_once(linfa))),
            ),
        ];
        for (column, check, timed) in rust_peers {
            match skip(&column) {
                Some(s) => columns.push((column, Ok(format!("skipped: about {s:.0} s per call expected")), None)),
                None => {
                    let verdict = check();
                    columns.push((column, verdict, Some(timed)));
                }
            }
        }

        let mut times = time_rounds(&mut columns, &mut workers, args.budget, &label, n)?;
        let cells: Vec<Cell> = columns
            .into_iter()
            .zip(&mut times)
            .map(|((column, verdict, timed), t)| {
                let timing = timed.map(|_| Timing { median_ms: median_ms(t), repeats: t.len() });
                Cell { column, timing, verdict }
            })
            .collect();
        let summary: Vec<String> = cells.iter().filter_map(|c| c.timing.map(|t| format!("{} {}", c.column, tables::fmt_ms(t.median_ms)))).collect();
        eprintln!("[{label}] done; medians (ms): {}", summary.join(", "));
        for c in &cells {
            if let Some(t) = c.timing {
                last.insert(c.column.clone(), (input.family, n, t.median_ms));
            }
        }
        rows.push(Row { name: input.name.clone(), points: n, clusters: ours.n_clusters, noise, cells });
    }

    let libraries: Vec<String> = workers.iter().map(|(_, w)| w.library.clone()).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    let versions = format!(
        "node-clustering vs {}, petal-clustering {}, linfa-clustering {}; rayon pool {threads} threads; load average (1, 5, 15 min) {load_before} at the start, {} at the end",
        libraries.join(", "),
        tables::crate_version("petal-clustering"),
        tables::crate_version("linfa-clustering"),
        load_average()
    );
    tables::print(&rows, &versions);
    let failures: Vec<String> = rows
        .iter()
        .flat_map(|r| {
            r.cells.iter().filter_map(move |c| c.verdict.as_ref().err().map(|e| format!("{} ({} points), {}: {e}", r.name, r.points, c.column)))
        })
        .collect();
    if failures.is_empty() {
        println!("\nAll labels agree (see the agreement table for what was asserted).");
        Ok(true)
    } else {
        eprintln!("\nLABELS DISAGREE:");
        for f in &failures {
            eprintln!("  {f}");
        }
        Ok(false)
    }
}

/// Timed rounds: in each, every implementation that is not skipped runs one block, in an
/// order rotated each round, so all of them see the same machine load. A block of a fast
/// implementation is an untimed call, then as many timed calls back to back as fill
/// about [`BLOCK`] (a hot loop, as timeit or criterion would run); a slow one's is a
/// single timed call. Returns the times per column (empty for skipped ones).
fn time_rounds(
    columns: &mut [(String, Result<String, String>, Option<Timed>)],
    workers: &mut [(Library, Worker)],
    budget: Duration,
    label: &str,
    n: usize,
) -> Result<Vec<Vec<Duration>>, String> {
    let mut run_block = |t: &mut Timed, count: usize, warm: bool| -> Result<Vec<Duration>, String> {
        match t {
            Timed::Rust(f) => {
                if warm {
                    f();
                }
                Ok((0..count).map(|_| f()).collect())
            }
            Timed::Worker(k, variant) => workers[*k].1.time(variant, count, warm),
        }
    };
    let active: Vec<usize> = (0..columns.len()).filter(|&i| columns[i].2.is_some()).collect();
    let mut blocks = vec![0; columns.len()];
    for &i in &active {
        let timed = columns[i].2.as_mut().expect("active");
        let once = run_block(timed, 1, false)?[0];
        blocks[i] = if once >= BLOCK { 1 } else { (BLOCK.as_secs_f64() / once.as_secs_f64().max(1e-7)).ceil().min(1e4) as usize };
    }
    let mut times: Vec<Vec<Duration>> = vec![Vec::new(); columns.len()];
    let total = budget * active.len() as u32;
    let start = Instant::now();
    let mut last_progress = Instant::now();
    let mut round = 0;
    while round < MIN_ROUNDS || (start.elapsed() < total && round < MAX_ROUNDS) {
        for k in 0..active.len() {
            let i = active[(k + round) % active.len()];
            let timed = columns[i].2.as_mut().expect("active");
            times[i].extend(run_block(timed, blocks[i], blocks[i] > 1)?);
        }
        round += 1;
        if last_progress.elapsed() > Duration::from_secs(10) || (round == 1 && n >= 10_000) {
            let so_far: Vec<String> =
                active.iter().map(|&i| format!("{} {}", columns[i].0, tables::fmt_ms(median_ms(&mut times[i].clone())))).collect();
            eprintln!("[{label}] {round} rounds, medians so far (ms): {}", so_far.join(", "));
            last_progress = Instant::now();
        }
    }
    Ok(times)
}
