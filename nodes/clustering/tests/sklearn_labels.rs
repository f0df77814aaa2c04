//! Our DBSCAN against scikit-learn's `sklearn.cluster.DBSCAN` on random sets: the same
//! partition and the same noise (labels up to renumbering), the same core points, and —
//! what our numbering rule promises — the very same cluster numbers.
//!
//! Python: `$RUNTIME_PYTHON` (default `python3`). If it cannot `import sklearn, numpy`
//! the test says so on stderr and passes, unless `RUNTIME_REQUIRE_SKLEARN=1`, then it
//! fails (`.ci/run` sets both, with a venv it creates).
//!
//! Inputs: `node_clustering::scenes::scene` (blobs plus clutter) at 50–2000 and 20 000
//! points and `scenes::blobs` at 20 000 (the grid path, with both forms of its neighbour
//! blocks), several seeds, with exact duplicates added (scattered copies and a stack of 12 copies
//! of one point), snapped to the scenes grid so that f32 (ours) and f64 (scikit-learn)
//! distances are both exact near eps (`scenes::snap_to_grid`), plus sparse lattices whose
//! neighbours sit at exactly eps. Every set is run through
//! scikit-learn's `auto` (k-d tree), `ball_tree` and `brute` neighbour searches.

use node_clustering::scenes::{self, GRID};
use node_clustering::{DbscanParams, NOISE, dbscan};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

const ALGORITHMS: [&str; 3] = ["auto", "ball_tree", "brute"];

/// Reads `manifest.txt` (`name eps min_pts` per line) and `name.f32` (n × 3 little-endian
/// f32) in the folder given as argv[1]; writes `name.<algorithm>.labels.i32` and
/// `name.<algorithm>.core.u8`.
const SCRIPT: &str = r#"
import sys
import numpy as np
import sklearn
from sklearn.cluster import DBSCAN
folder = sys.argv[1]
for line in open(f"{folder}/manifest.txt"):
    name, eps, min_pts = line.split()
    X = np.fromfile(f"{folder}/{name}.f32", dtype="<f4").reshape(-1, 3).astype(np.float64)
    for algorithm in ("auto", "ball_tree", "brute"):
        model = DBSCAN(eps=float(eps), min_samples=int(min_pts), algorithm=algorithm).fit(X)
        model.labels_.astype("<i4").tofile(f"{folder}/{name}.{algorithm}.labels.i32")
        core = np.zeros(len(X), dtype=np.uint8)
        core[model.core_sample_indices_] = 1
        core.tofile(f"{folder}/{name}.{algorithm}.core.u8")
print(sklearn.__version__)
"#;

/// Written straight to stderr: libtest captures `eprintln!` of passing tests, and a skip
/// must be visible.
fn say(msg: &str) {
    let _ = writeln!(std::io::stderr(), "sklearn_labels: {msg}");
}

/// `Err(reason)` if `python` cannot import scikit-learn and numpy.
fn check_python(python: &str) -> Result<(), String> {
    match Command::new(python)
        .args(["-c", "import sklearn, numpy"])
        .output()
    {
        Err(e) => Err(format!("cannot run `{python}`: {e}")),
        Ok(out) if !out.status.success() => {
            let err = String::from_utf8_lossy(&out.stderr);
            Err(format!(
                "`{python} -c 'import sklearn, numpy'` failed: {}",
                err.trim().lines().last().unwrap_or("")
            ))
        }
        Ok(_) => Ok(()),
    }
}

struct Case {
    name: String,
    points: Vec<[f32; 3]>,
    params: DbscanParams,
}

impl Case {
    fn new(name: String, points: Vec<[f32; 3]>, eps: f32, min_pts: usize, z_scale: f32) -> Case {
        let params = DbscanParams {
            eps,
            min_pts,
            z_scale,
        };
        Case {
            name,
            points,
            params,
        }
    }
}

/// A scene with duplicates: about 10 % of the points replaced by copies of other points,
/// and 12 copies of one point at the end; on the scenes grid.
fn points(n: usize, seed: u64) -> Vec<[f32; 3]> {
    let mut points = scenes::scene(n - 12, seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xD0B1E5);
    for i in 0..points.len() {
        if rng.random_bool(0.1) {
            points[i] = points[rng.random_range(0..points.len())];
        }
    }
    let stacked = points[rng.random_range(0..points.len())];
    points.extend(std::iter::repeat_n(stacked, 12));
    scenes::snap_to_grid(&mut points);
    points
}

/// The `≤ eps` boundary under stress: a cubic lattice of spacing 0.25 m (on the grid),
/// each site kept with probability 0.7, a few sites doubled; with eps 0.25 every
/// lattice neighbour is at exactly eps, so core flags hinge on counting those.
fn lattice(seed: u64) -> Vec<[f32; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x1A77);
    let mut points = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            for k in 0..8 {
                let p = [i, j, k].map(|c| 1.0 + 0.25 * c as f32);
                if rng.random_bool(0.7) {
                    points.push(p);
                    if rng.random_bool(0.05) {
                        points.push(p);
                    }
                }
            }
        }
    }
    points
}

/// Our squared-eps threshold (f32) and scikit-learn's (f64 from the decimal eps we pass)
/// must not have a possible squared distance (a multiple of `unit`) strictly between
/// them, or the two could legitimately disagree on that pair.
fn assert_thresholds_agree(eps: f32, unit: f64) {
    let ours = f64::from(eps * eps);
    let theirs = eps.to_string().parse::<f64>().expect("a float").powi(2);
    let (lo, hi) = (ours.min(theirs), ours.max(theirs));
    let next_above_lo = ((lo / unit).floor() + 1.0) * unit;
    assert!(
        ours == theirs || next_above_lo > hi,
        "eps {eps}: a squared distance on the grid lies between {lo} and {hi}; pick another eps"
    );
}

fn cases() -> Vec<Case> {
    // (eps, min_pts, z_scale): the node's defaults; eps on the grid (pairs at exactly eps
    // occur and count); large eps and min_pts; min_pts 1 (every point is core); a z_scale
    // (a power of two, so scaled z stays exact on a finer grid).
    let params: [(f32, usize, f32); 5] = [
        (0.2, 4, 1.0),
        (0.25, 3, 1.0),
        (0.5, 10, 1.0),
        (0.1, 1, 1.0),
        (0.3, 5, 0.5),
    ];
    let mut cases = Vec::new();
    for seed in [1u64, 2, 3] {
        for n in [50, 200, 700, 2000] {
            let points = points(n, seed);
            for &(eps, min_pts, z_scale) in &params {
                let unit = f64::from(GRID * z_scale.min(1.0)).powi(2);
                assert_thresholds_agree(eps, unit);
                let name = format!("s{seed}-n{n}-eps{eps}-m{min_pts}-z{z_scale}");
                cases.push(Case::new(name, points.clone(), eps, min_pts, z_scale));
            }
        }
    }
    // 20 000 points: the grid path, with both forms of its neighbour blocks (the indoor
    // box is compact enough for a table, the 20 m blobs cube is not).
    let mut blobs = scenes::blobs(20_000, 4);
    scenes::snap_to_grid(&mut blobs);
    for (name, points) in [("scene20k", points(20_000, 4)), ("blobs20k", blobs)] {
        for (eps, min_pts) in [(0.2f32, 4), (0.25, 3)] {
            let name = format!("{name}-eps{eps}-m{min_pts}");
            cases.push(Case::new(name, points.clone(), eps, min_pts, 1.0));
        }
    }
    for seed in [1u64, 2] {
        for (eps, min_pts) in [(0.25f32, 5), (0.25, 7)] {
            let name = format!("lattice-s{seed}-eps{eps}-m{min_pts}");
            cases.push(Case::new(name, lattice(seed), eps, min_pts, 1.0));
        }
    }
    cases
}

/// Distinct pairs whose scaled squared distance is exactly eps² (both sides must count
/// them as neighbours; exact on the grid).
fn pairs_at_exactly_eps(points: &[[f32; 3]], p: &DbscanParams) -> usize {
    let scaled: Vec<[f32; 3]> = points
        .iter()
        .map(|&[x, y, z]| [x, y, z * p.z_scale])
        .collect();
    let eps_squared = p.eps * p.eps;
    let mut count = 0;
    for (i, a) in scaled.iter().enumerate() {
        for b in &scaled[i + 1..] {
            let d: f32 = (0..3).map(|k| (a[k] - b[k]) * (a[k] - b[k])).sum();
            count += usize::from(d == eps_squared);
        }
    }
    count
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Same partition and same noise, up to renumbering: `Err` names the first point where
/// the two labelings cannot be mapped onto each other.
fn same_partition(ours: &[i32], theirs: &[i32]) -> Result<(), String> {
    if ours.len() != theirs.len() {
        return Err(format!("{} labels vs {}", ours.len(), theirs.len()));
    }
    let (mut forward, mut backward) = (HashMap::new(), HashMap::new());
    for (i, (&a, &b)) in ours.iter().zip(theirs).enumerate() {
        if (a == NOISE) != (b == NOISE) {
            return Err(format!(
                "point {i}: ours {a}, scikit-learn {b} (noise on one side only)"
            ));
        }
        if a == NOISE {
            continue;
        }
        let fa = *forward.entry(a).or_insert(b);
        let bb = *backward.entry(b).or_insert(a);
        if fa != b || bb != a {
            return Err(format!(
                "point {i}: ours {a}, scikit-learn {b}, but our cluster {a} is their {fa} elsewhere and their {b} is our {bb}"
            ));
        }
    }
    Ok(())
}

#[test]
fn labels_match_scikit_learn() {
    let python = std::env::var("RUNTIME_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let required = std::env::var("RUNTIME_REQUIRE_SKLEARN").is_ok_and(|v| v == "1");
    if let Err(why) = check_python(&python) {
        if required {
            panic!(
                "scikit-learn is required (RUNTIME_REQUIRE_SKLEARN=1) but {why}; set RUNTIME_PYTHON to a Python with scikit-learn and numpy"
            );
        }
        say(&format!(
            "SKIPPED: {why}. Set RUNTIME_PYTHON to a Python with scikit-learn and numpy to run it (RUNTIME_REQUIRE_SKLEARN=1 makes this a failure)."
        ));
        return;
    }

    let dir: PathBuf =
        std::env::temp_dir().join(format!("node-clustering-sklearn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp folder");
    let cases = cases();
    let mut manifest = String::new();
    for case in &cases {
        let scaled: Vec<u8> = case
            .points
            .iter()
            .flat_map(|&[x, y, z]| [x, y, z * case.params.z_scale])
            .flat_map(f32::to_le_bytes)
            .collect();
        std::fs::write(dir.join(format!("{}.f32", case.name)), scaled).expect("write points");
        manifest += &format!(
            "{} {} {}\n",
            case.name, case.params.eps, case.params.min_pts
        );
    }
    std::fs::write(dir.join("manifest.txt"), manifest).expect("write manifest");
    let out = Command::new(&python)
        .arg("-c")
        .arg(SCRIPT)
        .arg(&dir)
        .output()
        .expect("run python");
    assert!(
        out.status.success(),
        "{python} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let version = String::from_utf8_lossy(&out.stdout).trim().to_string();

    let mut failures = Vec::new();
    let (mut clusters, mut noise, mut border, mut at_eps) = (0, 0, 0, 0);
    for case in &cases {
        let ours = dbscan(&case.points, &case.params).expect("valid params");
        at_eps += pairs_at_exactly_eps(&case.points, &case.params);
        clusters += ours.n_clusters;
        noise += ours.labels.iter().filter(|&&l| l == NOISE).count();
        border += (0..ours.labels.len())
            .filter(|&i| ours.labels[i] != NOISE && !ours.core[i])
            .count();
        for algorithm in ALGORITHMS {
            let file = |ext: &str| dir.join(format!("{}.{algorithm}.{ext}", case.name));
            let labels: Vec<i32> = read(&file("labels.i32"))
                .chunks_exact(4)
                .map(|b| i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect();
            let core: Vec<bool> = read(&file("core.u8")).iter().map(|&b| b != 0).collect();
            let what = format!("{} (algorithm={algorithm})", case.name);
            if let Err(e) = same_partition(&ours.labels, &labels) {
                failures.push(format!("{what}: partitions differ: {e}"));
            } else if let Some(i) = (0..core.len()).find(|&i| core[i] != ours.core[i]) {
                failures.push(format!(
                    "{what}: point {i} is core {} for us, {} for scikit-learn",
                    ours.core[i], core[i]
                ));
            } else if ours.labels != labels {
                failures.push(format!("{what}: same partition, but numbered differently"));
            }
        }
    }
    if !failures.is_empty() {
        panic!(
            "our DBSCAN disagrees with scikit-learn {version} in {} of {} runs (inputs kept in {}):\n  {}",
            failures.len(),
            cases.len() * ALGORITHMS.len(),
            dir.display(),
            failures.join("\n  ")
        );
    }
    std::fs::remove_dir_all(&dir).ok();
    // The sets must exercise clusters, noise, border points and the `≤ eps` boundary, or
    // agreement means little.
    assert!(
        clusters > 500 && noise > 5_000 && border > 1_000 && at_eps > 0,
        "weak test sets: {clusters} clusters, {noise} noise, {border} border points, {at_eps} pairs at exactly eps"
    );
    say(&format!(
        "{} sets × {} algorithms agree with scikit-learn {version} ({clusters} clusters, {noise} noise and {border} border points, {at_eps} pairs at exactly eps, in all)",
        cases.len(),
        ALGORITHMS.len()
    ));
}
