//! DBSCAN side by side: `node_clustering::dbscan` vs scikit-learn, petal-clustering and
//! linfa-clustering, on identical inputs, with the labels cross-checked.
//!
//! `bash bench/clustering-peers/run.sh` (sets up the Python venv, builds, runs this).
//! Direct use: `clustering-peers [--python PY] [--budget SECONDS] [--max-points N]`.
//!
//! For each input (the `node_clustering::scenes` generator, snapped to its 2⁻⁸ m grid so
//! that every implementation's distance arithmetic is exact near eps; see
//! `scenes::snap_to_grid`): write the points as little-endian f32 for Python, run every
//! implementation once (warm-up; its labels are checked), then time rounds in which each
//! implementation runs a block, in an order rotated every round, so that all of them see
//! the same load on a shared machine (a block: an untimed call, then back-to-back timed
//! calls filling about 50 ms; or one timed call where one takes longer): at least 3
//! rounds, then until `--budget` seconds (default 2) per implementation have passed. Only the
//! clustering call is inside the clock (std::time::Instant around it; scikit-learn:
//! time.perf_counter around `DBSCAN(...).fit(X)` in a Python worker that stays up, so
//! neither Python's start nor the pipe is timed). Medians are reported.
//!
//! What is asserted (any failure: a message naming input, implementation and points, and
//! exit status 1 after the tables):
//! - scikit-learn (every variant): the same labels as ours, number for number (hence the
//!   same partition and noise), and the same core points.
//! - linfa-clustering: the same noise points, the same partition of our core points, and
//!   every other clustered point in a cluster having one of our core points within eps
//!   (a border point may legitimately go to another adjacent cluster; how many did is
//!   reported). Its algorithm visits clusters in seed order like scikit-learn, so 0 is
//!   expected.
//! - petal-clustering: the same, against our labels with clusters of fewer than min_pts
//!   points turned into noise (petal discards those; `cluster.len() >= min_samples` in
//!   its `fit`); how many points that affected is reported. petal counts neighbours at
//!   distance `< eps` (ours and scikit-learn `≤ eps`): on the grid with eps 0.2 no pair is
//!   within 1.7·10⁻⁵ m of eps, so that cannot matter here.

use linfa::ParamGuard;
use linfa::traits::Transformer;
use node_clustering::scenes::{self, TWO_PEOPLE};
use node_clustering::{Clustering, DbscanParams, NOISE, dbscan};
use petal_clustering::Fit;
use petal_neighbors::distance::Euclidean;
use std::collections::HashMap;
use std::hint::black_box;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, ChildStdout, Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

const EPS: f32 = 0.2;
const MIN_PTS: usize = 4;
/// Timed rounds per input: at least this many, then until the budget is spent…
const MIN_ROUNDS: usize = 3;
/// …or this many.
const MAX_ROUNDS: usize = 1_000;
/// A round gives each implementation about this long (or one call, if that is longer).
const BLOCK: Duration = Duration::from_millis(50);

struct Input {
    name: &'static str,
    points: Vec<[f32; 3]>,
}

fn inputs(max_points: usize) -> Vec<Input> {
    let all = [
        ("radar frame, 2 people", scenes::radar_frame(&TWO_PEOPLE, 40, 20, 11)),
        ("radar frame, 8 people", scenes::radar_frame(&scenes::people(8), 60, 120, 12)),
        ("scene 1k", scenes::scene(1_000, 7)),
        ("scene 10k", scenes::scene(10_000, 7)),
        ("scene 100k", scenes::scene(100_000, 7)),
    ];
    all.into_iter()
        .filter(|(_, p)| p.len() <= max_points)
        .map(|(name, mut points)| {
            scenes::snap_to_grid(&mut points);
            Input { name, points }
        })
        .collect()
}

#[derive(Clone, Copy)]
struct Timing {
    median_ms: f64,
    repeats: usize,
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

/// The Python process running scikit-learn (`sklearn_dbscan.py`): one command line in,
/// one reply line out.
struct Sklearn {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Sklearn {
    fn start(python: &str, script: &Path) -> Result<Self, String> {
        let mut child = Command::new(python)
            .arg(script)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("cannot run {python}: {e}"))?;
        let stdin = child.stdin.take().ok_or("no stdin")?;
        let stdout = BufReader::new(child.stdout.take().ok_or("no stdout")?);
        Ok(Sklearn { child, stdin, stdout })
    }

    fn ask(&mut self, command: &str) -> Result<String, String> {
        let fail = |e: String| format!("scikit-learn worker, `{command}`: {e} (is scikit-learn installed in that Python?)");
        writeln!(self.stdin, "{command}").and_then(|()| self.stdin.flush()).map_err(|e| fail(e.to_string()))?;
        let mut line = String::new();
        if self.stdout.read_line(&mut line).map_err(|e| fail(e.to_string()))? == 0 {
            return Err(fail("it exited".into()));
        }
        let line = line.trim().to_string();
        if line.starts_with("error") { Err(fail(line)) } else { Ok(line) }
    }

    /// `count` fits back to back, after an untimed one if `warm`.
    fn time(&mut self, variant: &str, count: usize, warm: bool) -> Result<Vec<Duration>, String> {
        let reply = self.ask(&format!("time {variant} {count} {}", u8::from(warm)))?;
        reply
            .split_whitespace()
            .map(|t| t.parse::<f64>().map(Duration::from_secs_f64).map_err(|e| format!("scikit-learn worker sent {t:?}: {e}")))
            .collect()
    }
}

impl Drop for Sklearn {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn squared_distance(a: &[f32; 3], b: &[f32; 3]) -> f32 {
    (0..3).map(|k| (a[k] - b[k]) * (a[k] - b[k])).sum()
}

/// Labels with clusters of fewer than `min_pts` points turned into noise (what petal does).
fn without_small_clusters(labels: &[i32], min_pts: usize) -> (Vec<i32>, usize) {
    let mut size: HashMap<i32, usize> = HashMap::new();
    for &l in labels.iter().filter(|&&l| l != NOISE) {
        *size.entry(l).or_default() += 1;
    }
    let mut dropped = 0;
    let out = labels
        .iter()
        .map(|&l| {
            if l != NOISE && size[&l] < min_pts {
                dropped += 1;
                NOISE
            } else {
                l
            }
        })
        .collect();
    (out, dropped)
}

fn describe(points: &[[f32; 3]], i: usize, ours: &[i32], theirs: &[i32], core: &[bool]) -> String {
    let kind = if core[i] { "core" } else if ours[i] == NOISE { "noise" } else { "border" };
    format!("point {i} {:?} ({kind} for us): ours {} theirs {}", points[i], ours[i], theirs[i])
}

/// scikit-learn: identical labels (numbering included) and identical core points.
fn check_exact(points: &[[f32; 3]], ours: &Clustering, labels: &[i32], core: &[bool]) -> Result<(), String> {
    if labels.len() != points.len() || core.len() != points.len() {
        return Err(format!("{} labels and {} core flags for {} points", labels.len(), core.len(), points.len()));
    }
    let label_diffs: Vec<usize> = (0..points.len()).filter(|&i| ours.labels[i] != labels[i]).collect();
    let core_diffs: Vec<usize> = (0..points.len()).filter(|&i| ours.core[i] != core[i]).collect();
    if label_diffs.is_empty() && core_diffs.is_empty() {
        return Ok(());
    }
    let mut msg = format!("{} labels and {} core flags differ", label_diffs.len(), core_diffs.len());
    for &i in label_diffs.iter().chain(&core_diffs).take(5) {
        msg += &format!("\n    {} (their core flag {})", describe(points, i, &ours.labels, labels, &ours.core), core[i]);
    }
    Err(msg)
}

/// petal / linfa: same noise, same partition of `expected`'s core points, any other
/// differing point a legitimate border of the cluster it got. Returns how many clustered
/// non-core points are in another cluster than in `expected`.
fn check_up_to_borders(points: &[[f32; 3]], expected: &[i32], core: &[bool], theirs: &[i32]) -> Result<usize, String> {
    if theirs.len() != points.len() {
        return Err(format!("{} labels for {} points", theirs.len(), points.len()));
    }
    let noise_diffs: Vec<usize> = (0..points.len()).filter(|&i| (expected[i] == NOISE) != (theirs[i] == NOISE)).collect();
    if let Some(&i) = noise_diffs.first() {
        return Err(format!("{} points are noise on one side only, e.g. {}", noise_diffs.len(), describe(points, i, expected, theirs, core)));
    }
    // Bijection between the two numberings, from core points only.
    let (mut to_theirs, mut to_ours) = (HashMap::new(), HashMap::new());
    for i in (0..points.len()).filter(|&i| core[i] && expected[i] != NOISE) {
        let a = *to_theirs.entry(expected[i]).or_insert(theirs[i]);
        let b = *to_ours.entry(theirs[i]).or_insert(expected[i]);
        if a != theirs[i] || b != expected[i] {
            return Err(format!("core points are partitioned differently, e.g. {}", describe(points, i, expected, theirs, core)));
        }
    }
    let eps_squared = EPS * EPS;
    let mut borders = 0;
    for i in (0..points.len()).filter(|&i| !core[i] && expected[i] != NOISE) {
        if to_theirs.get(&expected[i]) == Some(&theirs[i]) {
            continue;
        }
        let Some(&cluster) = to_ours.get(&theirs[i]) else {
            return Err(format!("a cluster without any of our core points: {}", describe(points, i, expected, theirs, core)));
        };
        let adjacent = (0..points.len()).any(|c| core[c] && expected[c] == cluster && squared_distance(&points[c], &points[i]) <= eps_squared);
        if !adjacent {
            return Err(format!("a point in a cluster with no core point within eps: {}", describe(points, i, expected, theirs, core)));
        }
        borders += 1;
    }
    Ok(borders)
}

#[derive(serde::Deserialize)]
struct Versions {
    sklearn: String,
    numpy: String,
    variants: Vec<String>,
}

/// One implementation's result on one input: column name, timing, agreement (or failure).
type Cell = (String, Timing, Result<String, String>);

struct Row {
    name: &'static str,
    points: usize,
    clusters: usize,
    noise: usize,
    cells: Vec<Cell>,
}

fn read_bytes(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

fn read_labels(prefix: &str) -> Result<(Vec<i32>, Vec<bool>), String> {
    let labels = read_bytes(Path::new(&format!("{prefix}.labels.i32")))?
        .chunks_exact(4)
        .map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let core = read_bytes(Path::new(&format!("{prefix}.core.u8")))?.iter().map(|&b| b != 0).collect();
    Ok((labels, core))
}

fn fmt_ms(ms: f64) -> String {
    if ms < 1.0 {
        format!("{ms:.3}")
    } else if ms < 10.0 {
        format!("{ms:.2}")
    } else if ms < 1000.0 {
        format!("{ms:.1}")
    } else {
        format!("{ms:.0}")
    }
}

fn crate_version(name: &str) -> String {
    let lock = include_str!("../Cargo.lock");
    let needle = format!("name = \"{name}\"\nversion = \"");
    lock.find(&needle)
        .and_then(|at| lock[at + needle.len()..].split('"').next())
        .map_or_else(|| "?".to_string(), |v| v.to_string())
}

struct Args {
    python: String,
    budget: Duration,
    max_points: usize,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args { python: "python3".into(), budget: Duration::from_secs(2), max_points: usize::MAX };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{a} needs a value"));
        match a.as_str() {
            "--python" => args.python = value()?,
            "--budget" => {
                let s: f64 = value()?.parse().map_err(|e| format!("--budget: {e}"))?;
                args.budget = Duration::try_from_secs_f64(s).map_err(|e| format!("--budget: {e}"))?;
            }
            "--max-points" => args.max_points = value()?.parse().map_err(|e| format!("--max-points: {e}"))?,
            "-h" | "--help" => {
                return Err("usage: clustering-peers [--python PY] [--budget SECONDS per implementation and input, default 2] [--max-points N]".into());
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

/// What is timed in a round: one of our Rust closures, or a scikit-learn variant.
enum Timed<'a> {
    Rust(Box<dyn FnMut() -> Duration + 'a>),
    Sklearn(String),
}

fn run(args: &Args) -> Result<bool, String> {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let data_dir = here.join("target/peers-data");
    std::fs::create_dir_all(&data_dir).map_err(|e| format!("{}: {e}", data_dir.display()))?;
    let mut sklearn = Sklearn::start(&args.python, &here.join("sklearn_dbscan.py"))?;
    let versions: Versions = serde_json::from_str(&sklearn.ask("versions")?).map_err(|e| format!("scikit-learn versions: {e}"))?;
    let params = DbscanParams { eps: EPS, min_pts: MIN_PTS, z_scale: 1.0 };
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().map_err(|e| e.to_string())?;
    let threads = rayon::current_num_threads();
    let mut rows = Vec::new();

    for input in inputs(args.max_points) {
        let points = &input.points;
        let n = points.len();
        let label = format!("{} ({n} points)", input.name);
        let stem = data_dir.join(input.name.replace([' ', ','], "_"));
        let data = stem.with_extension("f32");
        let bytes: Vec<u8> = points.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
        std::fs::write(&data, bytes).map_err(|e| format!("{}: {e}", data.display()))?;
        sklearn.ask(&format!("load {} {EPS} {MIN_PTS}", data.display()))?;

        // Warm-up runs, whose labels are checked.
        eprintln!("[{label}] warm-up and label checks");
        let ours = dbscan(points, &params)?;
        let noise = ours.labels.iter().filter(|&&l| l == NOISE).count();
        let mut columns: Vec<(String, Result<String, String>)> = vec![("ours".into(), Ok(format!("{} clusters", ours.n_clusters)))];

        // petal-clustering (ndarray 0.17): on its default rayon pool, and on one thread.
        let flat: Vec<f32> = points.iter().flatten().copied().collect();
        let array = ndarray::Array2::from_shape_vec((n, 3), flat.clone()).map_err(|e| e.to_string())?;
        let petal = || petal_clustering::Dbscan::new(EPS, MIN_PTS, Euclidean::default()).fit(&array, None);
        let petal_labels = |(clusters, _noise): (HashMap<usize, Vec<usize>>, Vec<usize>)| {
            let mut labels = vec![NOISE; n];
            for (id, members) in clusters {
                for i in members {
                    labels[i] = id as i32;
                }
            }
            labels
        };
        let (expected_petal, dropped) = without_small_clusters(&ours.labels, MIN_PTS);
        let petal_verdict = |labels: &[i32]| {
            check_up_to_borders(points, &expected_petal, &ours.core, labels)
                .map(|borders| format!("{borders} border points differ; {dropped} points of clusters < min_pts dropped, as petal does"))
        };
        columns.push((format!("petal {threads} thr"), petal_verdict(&petal_labels(petal()))));
        columns.push(("petal 1 thr".into(), petal_verdict(&petal_labels(one_thread.install(petal)))));

        // linfa-clustering (ndarray 0.16) with its default nearest-neighbour index (k-d tree).
        let array16 = ndarray16::Array2::from_shape_vec((n, 3), flat).map_err(|e| e.to_string())?;
        let linfa_params = linfa_clustering::Dbscan::params(MIN_PTS).tolerance(EPS).check().map_err(|e| e.to_string())?;
        let linfa = || linfa_params.transform(&array16);
        let linfa_labels: Vec<i32> = linfa().iter().map(|l| l.map_or(NOISE, |c| c as i32)).collect();
        let verdict = check_up_to_borders(points, &ours.labels, &ours.core, &linfa_labels).map(|b| format!("{b} border points differ"));
        columns.push(("linfa".into(), verdict));

        for variant in &versions.variants {
            let prefix = format!("{}.{variant}", stem.display());
            sklearn.ask(&format!("labels {variant} {prefix}"))?;
            let (labels, core) = read_labels(&prefix)?;
            let verdict = check_exact(points, &ours, &labels, &core).map(|()| "identical labels and core points".to_string());
            columns.push((format!("sklearn {variant}"), verdict));
        }

        // Timed rounds: in each, every implementation runs one block, in an order rotated
        // each round, so all of them see the same machine load. A block of a fast
        // implementation is an untimed call, then as many timed calls back to back as
        // fill about BLOCK (a hot loop, as timeit or criterion would run); a slow one's is
        // a single timed call.
        let mut timed: Vec<Timed> = vec![
            Timed::Rust(Box::new(|| time_once(|| dbscan(black_box(points), &params)))),
            Timed::Rust(Box::new(|| time_once(petal))),
            Timed::Rust(Box::new(|| time_once(|| one_thread.install(petal)))),
            Timed::Rust(Box::new(|| time_once(linfa))),
        ];
        timed.extend(versions.variants.iter().map(|v| Timed::Sklearn(v.clone())));
        let mut run_block = |t: &mut Timed, count: usize, warm: bool| -> Result<Vec<Duration>, String> {
            match t {
                Timed::Rust(f) => {
                    if warm {
                        f();
                    }
                    Ok((0..count).map(|_| f()).collect())
                }
                Timed::Sklearn(variant) => sklearn.time(variant, count, warm),
            }
        };
        let mut blocks = Vec::new();
        for t in &mut timed {
            let once = run_block(t, 1, false)?[0];
            blocks.push(if once >= BLOCK { 1 } else { (BLOCK.as_secs_f64() / once.as_secs_f64().max(1e-7)).ceil().min(1e4) as usize });
        }
        let mut times: Vec<Vec<Duration>> = vec![Vec::new(); timed.len()];
        let budget = args.budget * timed.len() as u32;
        let start = Instant::now();
        let mut last_progress = Instant::now();
        let mut round = 0;
        while round < MIN_ROUNDS || (start.elapsed() < budget && round < MAX_ROUNDS) {
            for k in 0..timed.len() {
                let i = (k + round) % timed.len();
                times[i].extend(run_block(&mut timed[i], blocks[i], blocks[i] > 1)?);
            }
            round += 1;
            if last_progress.elapsed() > Duration::from_secs(10) || (round == 1 && n >= 10_000) {
                let so_far: Vec<String> = columns.iter().zip(&times).map(|((c, _), t)| format!("{c} {}", fmt_ms(median_ms(&mut t.clone())))).collect();
                eprintln!("[{label}] {round} rounds, medians so far (ms): {}", so_far.join(", "));
                last_progress = Instant::now();
            }
        }
        let cells: Vec<Cell> = columns
            .into_iter()
            .zip(&mut times)
            .map(|((column, verdict), t)| (column, Timing { median_ms: median_ms(t), repeats: t.len() }, verdict))
            .collect();
        let summary: Vec<String> = cells.iter().map(|(c, t, _)| format!("{c} {}", fmt_ms(t.median_ms))).collect();
        eprintln!("[{label}] done, {round} rounds; medians (ms): {}", summary.join(", "));
        rows.push(Row { name: input.name, points: n, clusters: ours.n_clusters, noise, cells });
    }

    let versions = format!("scikit-learn {}, numpy {}", versions.sklearn, versions.numpy);
    print_tables(&rows, &versions, threads);
    let failures: Vec<String> = rows
        .iter()
        .flat_map(|r| r.cells.iter().filter_map(move |(col, _, v)| v.as_ref().err().map(|e| format!("{} ({} points), {col}: {e}", r.name, r.points))))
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

fn print_tables(rows: &[Row], versions: &str, threads: usize) {
    let Some(first) = rows.first() else { return };
    let columns: Vec<&str> = first.cells.iter().map(|(c, _, _)| c.as_str()).collect();
    println!(
        "DBSCAN eps {EPS}, min_pts {MIN_PTS}; median ms of the clustering call (repeats in the agreement table); \
         node-clustering vs petal-clustering {}, linfa-clustering {}, {versions}; rayon pool {threads} threads\n",
        crate_version("petal-clustering"),
        crate_version("linfa-clustering"),
    );
    println!("| input | points | clusters | noise | {} |", columns.join(" | "));
    println!("|---|---:|---:|---:|{}", "---:|".repeat(columns.len()));
    for r in rows {
        let cells: Vec<String> = r.cells.iter().map(|(_, t, v)| format!("{}{}", fmt_ms(t.median_ms), if v.is_err() { " ✗" } else { "" })).collect();
        println!("| {} | {} | {} | {} | {} |", r.name, r.points, r.clusters, r.noise, cells.join(" | "));
    }
    println!("\nSpeed-up of ours (their median / our median):\n");
    println!("| input | points | {} |", columns[1..].join(" | "));
    println!("|---|---:|{}", "---:|".repeat(columns.len() - 1));
    for r in rows {
        let ours = r.cells[0].1.median_ms;
        let cells: Vec<String> = r.cells[1..].iter().map(|(_, t, _)| format!("{:.1}×", t.median_ms / ours)).collect();
        println!("| {} | {} | {} |", r.name, r.points, cells.join(" | "));
    }
    println!("\nAgreement with ours (repeats timed):\n");
    println!("| input | implementation | repeats | result |");
    println!("|---|---|---:|---|");
    for r in rows {
        for (col, t, v) in &r.cells {
            let verdict = match v {
                Ok(s) => s.clone(),
                Err(e) => format!("✗ {}", e.lines().next().unwrap_or("")),
            };
            println!("| {} | {col} | {} | {verdict} |", r.name, t.repeats);
        }
    }
}
