//! The pipeline's per-cluster feature CSV: loading, the subject and random splits, and the
//! per-object frame histories the LSTM reads.

use std::collections::HashMap;
use std::path::Path;

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use schemas::{FeatureSet, N_FEATURES};

/// Output order of every model: index 0 drone, 1 human, 2 noise (CSV label −1).
pub const CLASSES: [&str; 3] = ["drone", "human", "noise"];
pub const N_CLASSES: usize = CLASSES.len();
pub const NOISE: usize = 2;

/// LSTM history length in frames (the current frame included).
pub const SEQ_LEN: usize = 8;
/// A cluster continues an earlier one of the same scenario if their (x, y) centroids are closer.
pub const MATCH_RADIUS_M: f32 = 0.5;
/// How many frames back a match may reach (a dropped frame or a missed detection in between).
pub const MAX_FRAME_GAP: i64 = 2;

/// The CSV columns this tool writes (the pipeline's format, fixed).
pub const HEADER: &str = "scenario,seq,stamp_ns,cluster_id,object_id,label,purity,center_x,center_y,center_z,extent_x,extent_y,extent_z,mean_power,mean_velocity,n_points,velocity_spread";

#[derive(Clone, Debug)]
pub struct Row {
    pub scenario: usize,
    pub seq: i64,
    pub class: usize,
    pub x: [f32; N_FEATURES],
}

pub struct Dataset {
    pub scenarios: Vec<String>,
    pub rows: Vec<Row>,
    /// Rows `..primary_rows` come from the pipeline's own file; later ones were added by
    /// `add_noise_rows` (scored separately, so the figure for the deployed pipeline's
    /// clusters is never hidden inside the augmented set's).
    pub primary_rows: usize,
    /// The feature columns the file holds (the pipeline's `features` node `set`).
    pub set: FeatureSet,
}

/// Maps the CSV label (0 drone, 1 human, −1 noise) to the class index.
fn class_of(label: i64) -> Option<usize> {
    match label {
        0 => Some(0),
        1 => Some(1),
        -1 => Some(NOISE),
        _ => None,
    }
}

impl Dataset {
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    pub fn parse(text: &str) -> Result<Self, String> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines
            .next()
            .ok_or("empty file")?
            .trim()
            .split(',')
            .collect();
        let col = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .ok_or(format!("no column `{name}`"))
        };
        let (c_scen, c_seq, c_label) = (col("scenario")?, col("seq")?, col("label")?);
        // The set is read off the header, so a model can never be trained on one set and
        // labelled with the other's names.
        let set = FeatureSet::ALL.into_iter().find(|set| set.names().iter().all(|n| header.contains(n))).ok_or_else(|| {
            let missing = |set: FeatureSet| set.names().iter().filter(|n| !header.contains(n)).copied().collect::<Vec<_>>().join(", ");
            format!(
                "the header has neither the paper's feature columns (missing {}) nor the robust set's (missing {})",
                missing(FeatureSet::Paper),
                missing(FeatureSet::Robust)
            )
        })?;
        let c_feat: Vec<usize> = set
            .names()
            .iter()
            .map(|n| col(n))
            .collect::<Result<_, _>>()?;
        let mut scenarios = Vec::new();
        let mut index: HashMap<String, usize> = HashMap::new();
        let mut rows = Vec::new();
        for (lineno, line) in lines.enumerate() {
            let f: Vec<&str> = line.trim().split(',').collect();
            if f.len() < header.len() {
                continue; // blank or truncated line
            }
            let bad = || format!("line {}: bad value", lineno + 2);
            let label: i64 = f[c_label].parse().map_err(|_| bad())?;
            let Some(class) = class_of(label) else {
                return Err(bad());
            };
            let mut x = [0f32; N_FEATURES];
            for (xi, &c) in x.iter_mut().zip(&c_feat) {
                *xi = f[c].parse().map_err(|_| bad())?;
            }
            if x.iter().any(|v| !v.is_finite()) {
                continue;
            }
            let name = f[c_scen];
            let scenario = *index.entry(name.to_string()).or_insert_with(|| {
                scenarios.push(name.to_string());
                scenarios.len() - 1
            });
            rows.push(Row {
                scenario,
                seq: f[c_seq].parse().map_err(|_| bad())?,
                class,
                x,
            });
        }
        let primary_rows = rows.len();
        Ok(Self {
            scenarios,
            rows,
            primary_rows,
            set,
        })
    }

    /// Appends the noise rows of `other` (hard negatives from another clustering of the same
    /// scenes) as scenarios of their own: same names, so the subject split puts them on the
    /// side of their scene, but separate histories, so the LSTM never chains a cluster of one
    /// clustering onto a cluster of the other. Returns how many rows were added.
    pub fn add_noise_rows(&mut self, other: Dataset) -> Result<usize, String> {
        self.same_set(&other)?;
        let offset = self.scenarios.len();
        self.scenarios.extend(other.scenarios);
        let before = self.rows.len();
        self.rows.extend(
            other
                .rows
                .into_iter()
                .filter(|r| r.class == NOISE)
                .map(|mut r| {
                    r.scenario += offset;
                    r
                }),
        );
        Ok(self.rows.len() - before)
    }

    /// Appends every row of `other` as scenarios of their own (see `add_noise_rows`).
    pub fn add_rows(&mut self, other: Dataset) -> Result<usize, String> {
        self.same_set(&other)?;
        let offset = self.scenarios.len();
        self.scenarios.extend(other.scenarios);
        let n = other.rows.len();
        self.rows.extend(other.rows.into_iter().map(|mut r| {
            r.scenario += offset;
            r
        }));
        Ok(n)
    }

    fn same_set(&self, other: &Dataset) -> Result<(), String> {
        if other.set == self.set {
            return Ok(());
        }
        Err(format!(
            "holds the `{}` feature set but the main data the `{}` set; write every file with the same features `set`",
            other.set.name(),
            self.set.name()
        ))
    }

    pub fn class_counts(&self, idx: &[usize]) -> [usize; N_CLASSES] {
        let mut n = [0; N_CLASSES];
        for &i in idx {
            n[self.rows[i].class] += 1;
        }
        n
    }

    /// For every row, the indices of the rows forming its `SEQ_LEN`-frame history, oldest
    /// first, ending with the row itself. A cluster continues the nearest (x, y) centroid of
    /// the latest earlier frame of its scenario (at most `MAX_FRAME_GAP` frames back) within
    /// `MATCH_RADIUS_M`, greedily by distance, one successor per predecessor. Short histories
    /// are padded by repeating their first row.
    pub fn histories(&self) -> Vec<[usize; SEQ_LEN]> {
        // Rows of each (scenario, frame), frames in time order.
        let mut frames: HashMap<(usize, i64), Vec<usize>> = HashMap::new();
        for (i, r) in self.rows.iter().enumerate() {
            frames.entry((r.scenario, r.seq)).or_default().push(i);
        }
        let mut keys: Vec<(usize, i64)> = frames.keys().copied().collect();
        keys.sort_unstable();
        let mut prev_of: Vec<Option<usize>> = vec![None; self.rows.len()];
        for w in keys.windows(2) {
            let ((s0, f0), (s1, f1)) = (w[0], w[1]);
            if s0 != s1 || f1 - f0 > MAX_FRAME_GAP {
                continue;
            }
            let (before, now) = (&frames[&w[0]], &frames[&w[1]]);
            let mut pairs = Vec::new();
            for &a in now {
                for &b in before {
                    let (ra, rb) = (&self.rows[a].x, &self.rows[b].x);
                    let d = (ra[0] - rb[0]).hypot(ra[1] - rb[1]);
                    if d <= MATCH_RADIUS_M {
                        pairs.push((d, a, b));
                    }
                }
            }
            pairs.sort_by(|p, q| p.0.total_cmp(&q.0).then((p.1, p.2).cmp(&(q.1, q.2))));
            let mut taken = std::collections::HashSet::new();
            for (_, a, b) in pairs {
                if prev_of[a].is_none() && taken.insert(b) {
                    prev_of[a] = Some(b);
                }
            }
        }
        (0..self.rows.len())
            .map(|i| {
                let mut chain = vec![i];
                while chain.len() < SEQ_LEN {
                    match prev_of[*chain.last().unwrap()] {
                        Some(p) => chain.push(p),
                        None => break,
                    }
                }
                let first = *chain.last().unwrap();
                chain.resize(SEQ_LEN, first);
                chain.reverse();
                chain.try_into().unwrap()
            })
            .collect()
    }
}

/// The object identity of a scenario: the digit of its variant (`w3`, `d3`, `p3` → 3), or
/// `None` for `multi-*` scenes (several identities at once).
pub fn identity(scenario: &str) -> Option<u32> {
    let variant = scenario.split('-').nth(1)?;
    if scenario.starts_with("multi") {
        return None;
    }
    variant.chars().last()?.to_digit(10)
}

/// Scenario type (first name token), used to stratify the validation scenarios.
fn kind(scenario: &str) -> &str {
    scenario.split('-').next().unwrap_or(scenario)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SplitKind {
    Subject,
    Random,
}

impl SplitKind {
    pub fn name(self) -> &'static str {
        match self {
            SplitKind::Subject => "subject",
            SplitKind::Random => "random",
        }
    }
}

/// Row indices of one run's train / validation / test sets.
pub struct Split {
    pub train: Vec<usize>,
    pub val: Vec<usize>,
    pub test: Vec<usize>,
}

/// Fraction of the training part held out for early stopping.
const VAL_FRACTION: f64 = 0.15;

impl Split {
    /// Subject split: test = every scenario of identity 3 plus all `multi-*` scenes; the
    /// validation slice is whole training scenarios (≈15 % per scenario type, seeded), so
    /// early stopping never sees frames of a scene it trains on.
    /// Random split: the paper's 70/30 by row, validation 15 % of the training rows.
    pub fn new(ds: &Dataset, kind_: SplitKind, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        match kind_ {
            SplitKind::Subject => {
                let is_test: Vec<bool> = ds
                    .scenarios
                    .iter()
                    .map(|s| identity(s).is_none_or(|d| d == 3))
                    .collect();
                // Stratify validation scenarios by type, in name order so the seed alone decides.
                let mut by_kind: Vec<(&str, Vec<usize>)> = Vec::new();
                let mut order: Vec<usize> =
                    (0..ds.scenarios.len()).filter(|&s| !is_test[s]).collect();
                order.sort_by(|&a, &b| ds.scenarios[a].cmp(&ds.scenarios[b]));
                for s in order {
                    let k = kind(&ds.scenarios[s]);
                    match by_kind.iter_mut().find(|(kk, _)| *kk == k) {
                        Some((_, v)) => v.push(s),
                        None => by_kind.push((k, vec![s])),
                    }
                }
                let mut is_val = vec![false; ds.scenarios.len()];
                for (_, mut v) in by_kind {
                    v.shuffle(&mut rng);
                    let n = ((v.len() as f64 * VAL_FRACTION).round() as usize)
                        .max(1)
                        .min(v.len() - 1);
                    for &s in &v[..n] {
                        is_val[s] = true;
                    }
                }
                let mut sp = Split {
                    train: vec![],
                    val: vec![],
                    test: vec![],
                };
                for (i, r) in ds.rows.iter().enumerate() {
                    if is_test[r.scenario] {
                        sp.test.push(i)
                    } else if is_val[r.scenario] {
                        sp.val.push(i)
                    } else {
                        sp.train.push(i)
                    }
                }
                sp
            }
            SplitKind::Random => {
                let mut idx: Vec<usize> = (0..ds.rows.len()).collect();
                idx.shuffle(&mut rng);
                let n_test = (idx.len() as f64 * 0.3).round() as usize;
                let test = idx[..n_test].to_vec();
                let rest = &idx[n_test..];
                let n_val = (rest.len() as f64 * VAL_FRACTION).round() as usize;
                Split {
                    val: rest[..n_val].to_vec(),
                    train: rest[n_val..].to_vec(),
                    test,
                }
            }
        }
    }
}

/// Per-feature smallest and largest value over `idx`.
pub fn min_max(ds: &Dataset, idx: &[usize]) -> ([f32; N_FEATURES], [f32; N_FEATURES]) {
    let mut lo = [f32::INFINITY; N_FEATURES];
    let mut hi = [f32::NEG_INFINITY; N_FEATURES];
    for &i in idx {
        for (k, &v) in ds.rows[i].x.iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    (lo, hi)
}

/// Per-feature mean and standard deviation over `idx` (std floored so constant features
/// don't divide by zero).
pub fn mean_std(ds: &Dataset, idx: &[usize]) -> ([f32; N_FEATURES], [f32; N_FEATURES]) {
    let n = idx.len().max(1) as f64;
    let mut mean = [0f64; N_FEATURES];
    let mut var = [0f64; N_FEATURES];
    for &i in idx {
        for (m, &v) in mean.iter_mut().zip(&ds.rows[i].x) {
            *m += v as f64 / n;
        }
    }
    for &i in idx {
        for ((s, &m), &v) in var.iter_mut().zip(&mean).zip(&ds.rows[i].x) {
            *s += (v as f64 - m).powi(2) / n;
        }
    }
    (
        mean.map(|m| m as f32),
        var.map(|v| (v.sqrt() as f32).max(1e-6)),
    )
}

/// A synthetic dataset in the pipeline's CSV format, for development and tests before the
/// real one exists: walkers (large, slow, weak), drones (small, fast, spread doppler) and
/// clutter, each identity with its own offsets so the subject split means something.
pub fn synthetic_csv(seed: u64, frames: i64) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = format!("{HEADER}\n");
    let mut scenes: Vec<(String, Vec<(usize, u32)>)> = Vec::new();
    for id in 1..=3u32 {
        for path in ["circle", "straight-x", "diagonal-up"] {
            scenes.push((format!("human-w{id}-{path}-slow"), vec![(1, id)]));
            scenes.push((format!("drone-d{id}-{path}-fast"), vec![(0, id)]));
            scenes.push((format!("above-p{id}-{path}-slow"), vec![(1, id), (0, id)]));
        }
    }
    for m in 1..=3 {
        scenes.push((format!("multi-{m:02}"), vec![(1, 1), (1, 2), (0, 3)]));
    }
    for (name, objects) in scenes {
        let phase: f32 = rng.random_range(0.0..std::f32::consts::TAU);
        for seq in 0..frames {
            let t = seq as f32 * 0.05;
            let mut cid = 0;
            for (k, &(class, id)) in objects.iter().enumerate() {
                if rng.random_bool(0.1) {
                    continue; // missed detection
                }
                let a = phase + k as f32 * 2.0 + t * 0.4;
                let (cx, cy) = (2.0 * a.cos(), 3.5 + 2.0 * a.sin());
                let o = id as f32 * 0.1;
                let n = |rng: &mut ChaCha8Rng, s: f32| rng.random_range(-s..s);
                let v = if class == 1 {
                    [
                        cx,
                        cy,
                        1.0 + o + n(&mut rng, 0.2),
                        0.5 + n(&mut rng, 0.2),
                        0.4 + n(&mut rng, 0.2),
                        1.4 + o + n(&mut rng, 0.4),
                        8.0 + n(&mut rng, 3.0),
                        0.8 + n(&mut rng, 0.6),
                        30.0 + n(&mut rng, 15.0),
                        0.6 + o + n(&mut rng, 0.3),
                    ]
                } else {
                    [
                        cx,
                        cy,
                        1.8 + o + n(&mut rng, 0.3),
                        0.3 + n(&mut rng, 0.15),
                        0.3 + n(&mut rng, 0.15),
                        0.3 + n(&mut rng, 0.2),
                        6.0 + o + n(&mut rng, 3.0),
                        1.2 + n(&mut rng, 0.8),
                        12.0 + n(&mut rng, 8.0),
                        1.5 + o + n(&mut rng, 0.6),
                    ]
                };
                let label = if class == 1 { 1 } else { 0 };
                out += &row_line(&name, seq, cid, k as i32, label, &v);
                cid += 1;
            }
            for _ in 0..rng.random_range(0..3) {
                let n = |rng: &mut ChaCha8Rng, lo: f32, hi: f32| rng.random_range(lo..hi);
                let v = [
                    n(&mut rng, -2.5, 2.5),
                    n(&mut rng, 0.5, 7.0),
                    n(&mut rng, 0.0, 2.5),
                    n(&mut rng, 0.05, 0.6),
                    n(&mut rng, 0.05, 0.6),
                    n(&mut rng, 0.05, 1.0),
                    n(&mut rng, 2.0, 9.0),
                    n(&mut rng, -0.5, 0.5),
                    n(&mut rng, 3.0, 15.0),
                    n(&mut rng, 0.0, 0.8),
                ];
                out += &row_line(&name, seq, cid, -1, -1, &v);
                cid += 1;
            }
        }
    }
    out
}

fn row_line(
    scenario: &str,
    seq: i64,
    cid: i32,
    oid: i32,
    label: i32,
    v: &[f32; N_FEATURES],
) -> String {
    let vals: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!(
        "{scenario},{seq},{},{cid},{oid},{label},1.0,{}\n",
        seq * 50_000_000,
        vals.join(",")
    )
}

#[cfg(test)]
mod tests;
