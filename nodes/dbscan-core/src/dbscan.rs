//! Exact DBSCAN (Ester et al. 1996) with scikit-learn's labelling.
//!
//! Semantics, all distances Euclidean in the *scaled* space `(x, y, z · z_scale)`:
//!
//! - **core**: at least `min_pts` points, itself included, lie within distance `≤ eps`;
//! - **clusters** are the connected components of core points (two cores are connected
//!   when within `eps`), numbered `0, 1, …` in the order of their lowest-index core point;
//! - **border**: a non-core point within `eps` of some core point. It joins the cluster
//!   with the *lowest number* among those having a core point within `eps` of it — which
//!   is what scikit-learn does (it expands clusters one after another, seeding each at
//!   the lowest-index unlabelled core point, and never relabels a point);
//! - **noise** (`-1`): everything else, and every point with a non-finite coordinate
//!   (after scaling): such a point is never core, never a neighbour, never an error.
//!
//! Labels therefore depend only on the input order, not on how a cluster is traversed.

use crate::grid;
use crate::neighbours::{Budget, CoreLists, Neighbours};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Label of a point that belongs to no cluster.
pub const NOISE: i32 = -1;

/// Parameters; also the `dbscan` node's config (hence the serde attributes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DbscanParams {
    /// Neighbourhood radius in metres of the scaled space.
    pub eps: f32,
    /// Points (the point itself included) within `eps` that make a point core.
    pub min_pts: usize,
    /// Multiplies z before distances: < 1 merges vertically spread points (a standing
    /// person), > 1 separates objects stacked above each other (a drone over a head).
    pub z_scale: f32,
}

impl Default for DbscanParams {
    fn default() -> Self {
        DbscanParams {
            eps: 0.2,
            min_pts: 4,
            z_scale: 1.0,
        }
    }
}

impl DbscanParams {
    /// Errors name the node's config keys, so the runtime can show them unchanged.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |key: &str, value: f32| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(format!(
                    "config.{key}: must be finite and > 0 (got {value})"
                ))
            }
        };
        positive("eps", self.eps)?;
        if self.min_pts < 1 {
            return Err("config.min_pts: must be at least 1 (got 0)".to_string());
        }
        positive("z_scale", self.z_scale)
    }
}

/// The result: one label and one core flag per input point, in input order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Clustering {
    /// Cluster number per point, [`NOISE`] for noise.
    pub labels: Vec<i32>,
    pub n_clusters: usize,
    pub core: Vec<bool>,
}

/// Clusters `points` (`[x, y, z]` in metres). Errors only on invalid parameters or more
/// than `i32::MAX` points (labels are `i32`).
pub fn dbscan(points: &[[f32; 3]], params: &DbscanParams) -> Result<Clustering, String> {
    let search = if points.len() < GRID_FROM {
        Search::BruteForce
    } else {
        Search::Grid
    };
    dbscan_with(points, params, search)
}

/// [`dbscan`] on a named path, for measurements (the same result on every path):
/// `"pairwise"`, `"kd-tree"`, `"grid"` (what [`dbscan`] uses from [`GRID_FROM`] points:
/// the sparse grid or the eps/√3 grid, by occupancy), `"sparse-grid"`, `"dense-grid"`
/// (each grid forced; they still fall back where they cannot run).
#[doc(hidden)]
pub fn dbscan_on_path(
    points: &[[f32; 3]],
    params: &DbscanParams,
    path: &str,
) -> Result<Clustering, String> {
    let search = match path {
        "pairwise" => Search::BruteForce,
        "kd-tree" => Search::KdTree,
        "grid" => Search::Grid,
        "sparse-grid" => Search::SparseGrid,
        "dense-grid" => Search::DenseGrid,
        other => return Err(format!("unknown path {other}")),
    };
    dbscan_with(points, params, search)
}

/// From this many points on, the grid paths (module `grid`) are used; below, the pairwise
/// scan. Measured crossover (the `crossover` test, ignored by default): the sparse grid
/// ties with the pairwise scan at 100 points of indoor scene and radar frame and wins
/// from 150–160 (by 3× at 400), the eps/√3 grid wins from 100 on the crowded blobs; see
/// nodes/clustering/README.md, "How it is computed".
pub(crate) const GRID_FROM: usize = 150;

/// How neighbourhoods are found; all give identical results (tested).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Search {
    BruteForce,
    KdTree,
    /// [`Search::SparseGrid`] where the cells of eps hold few points each, else
    /// [`Search::DenseGrid`].
    Grid,
    /// Cells of eps, pair by pair (module `grid::sparse`), whatever the occupancy; a
    /// cloud over its pair budget goes to [`Search::DenseGrid`].
    SparseGrid,
    /// Cells of eps/√3 (module `grid`); falls back to [`Search::KdTree`] where the grid
    /// does not fit (eps below 10⁻¹⁵ or above 10¹⁵, or an extent of more than 2⁶⁴ cells).
    DenseGrid,
}

pub(crate) fn dbscan_with(
    points: &[[f32; 3]],
    params: &DbscanParams,
    search: Search,
) -> Result<Clustering, String> {
    dbscan_budgeted(points, params, search, Budget::DEFAULT)
}

/// The grid path with its per-cell phases on the current rayon pool (`threads` calls it
/// inside `ThreadPool::install`); the same result as [`dbscan_with`] `Search::Grid`.
pub(crate) fn dbscan_parallel(
    points: &[[f32; 3]],
    params: &DbscanParams,
) -> Result<Clustering, String> {
    check(points, params)?;
    let scaled: Vec<[f32; 3]> = points.par_iter().map(|&p| scale(p, params)).collect();
    match grid::dbscan_parallel(&scaled, params.eps, params.min_pts) {
        Some(clustering) => Ok(clustering),
        None => dbscan_with(points, params, Search::KdTree), // rare: single-threaded
    }
}

/// Errors on invalid parameters or more points than `i32` labels can number.
fn check(points: &[[f32; 3]], params: &DbscanParams) -> Result<(), String> {
    params.validate()?;
    if i32::try_from(points.len()).is_err() {
        return Err(format!(
            "{} points: at most {} can be labelled",
            points.len(),
            i32::MAX
        ));
    }
    Ok(())
}

/// A point in the space distances are measured in.
fn scale([x, y, z]: [f32; 3], params: &DbscanParams) -> [f32; 3] {
    [x, y, z * params.z_scale]
}

/// [`dbscan_with`] with an explicit budget for the neighbour lists pass 1 keeps for
/// pass 2 (any budget gives the same result; the tests run none, small and unlimited).
/// The grid path keeps no lists and ignores it.
pub(crate) fn dbscan_budgeted(
    points: &[[f32; 3]],
    params: &DbscanParams,
    search: Search,
    budget: Budget,
) -> Result<Clustering, String> {
    check(points, params)?;
    let scaled: Vec<[f32; 3]> = points.iter().map(|&p| scale(p, params)).collect();
    let layout = match search {
        Search::Grid => Some(grid::Layout::Auto),
        Search::SparseGrid => Some(grid::Layout::Sparse),
        Search::DenseGrid => Some(grid::Layout::Dense),
        Search::BruteForce | Search::KdTree => None,
    };
    let search = match layout {
        Some(layout) => match grid::dbscan(&scaled, params.eps, params.min_pts, layout) {
            Some(clustering) => return Ok(clustering),
            None => Search::KdTree,
        },
        None => search,
    };
    let neighbours = Neighbours::new(&scaled, params.eps, search);

    // Pass 1: core flags, each point queried once. The neighbour lists of core points
    // (the only ones pass 2 walks) are kept while they fit the budget; from the first
    // point whose list would not fit on, nothing more is kept and the remaining points
    // only get the cheaper "at least min_pts?" test, their lists being queried again in
    // pass 2. Either way each point's neighbourhood is the same set.
    let CoreLists { mut core, lists } = CoreLists::build(&neighbours, params.min_pts, budget);
    core.extend((core.len()..scaled.len()).map(|i| neighbours.has_at_least(i, params.min_pts)));

    // Pass 2: expand clusters in seed order with an explicit stack (no recursion). A point
    // is labelled when first reached and only core points are pushed, so each point is
    // pushed at most once and the stack never exceeds n.
    let mut labels = vec![NOISE; scaled.len()];
    let mut n_clusters = 0;
    let mut stack: Vec<u32> = Vec::new();
    for seed in 0..scaled.len() {
        if !core[seed] || labels[seed] != NOISE {
            continue;
        }
        let cluster = n_clusters as i32; // < n ≤ i32::MAX, checked above
        n_clusters += 1;
        labels[seed] = cluster;
        stack.push(seed as u32);
        while let Some(p) = stack.pop() {
            let mut visit = |q: usize| {
                if labels[q] == NOISE {
                    labels[q] = cluster;
                    if core[q] {
                        stack.push(q as u32);
                    }
                }
            };
            match lists.get(p as usize) {
                Some(list) => list.iter().for_each(|&q| visit(q as usize)),
                None => neighbours.for_each(p as usize, visit),
            }
        }
    }
    Ok(Clustering {
        labels,
        n_clusters,
        core,
    })
}

#[cfg(test)]
mod cache_tests {
    //! The neighbour-list cache (pass 1 → pass 2) against its over-budget fallback. The
    //! labels themselves are checked against an O(n²) reference and scikit-learn
    //! elsewhere; here every budget must give the same result as every other.
    use super::*;
    use crate::neighbours::{CoreLists, Neighbours};
    use crate::tests::{lattice_points, origin_in_a_ring_just_beyond, params, uniform_cube};

    const NONE: Budget = Budget {
        per_point: 0,
        base: 0,
    };
    const UNLIMITED: Budget = Budget {
        per_point: usize::MAX,
        base: usize::MAX,
    };
    const fn budget(per_point: usize, base: usize) -> Budget {
        Budget { per_point, base }
    }
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// How many points of `points` get a cached list under `budget`.
    fn cached(points: &[[f32; 3]], p: &DbscanParams, search: Search, budget: Budget) -> usize {
        CoreLists::build(&Neighbours::new(points, p.eps, search), p.min_pts, budget)
            .lists
            .len()
    }

    #[test]
    fn every_budget_gives_the_same_labels() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut partial, mut full) = (0, 0);
        for round in 0..150 {
            let n = rng.random_range(0..700);
            let spread = rng.random_range(0.05f32..1.0);
            let mut points = uniform_cube(&mut rng, n, spread);
            if rng.random_bool(0.2) && n > 0 {
                let k = rng.random_range(0..n);
                points[k] = [f32::NAN, 0.0, 0.0];
            }
            let p = DbscanParams {
                eps: rng.random_range(0.02..0.3),
                min_pts: rng.random_range(1..12),
                z_scale: 1.0,
            };
            for search in [Search::BruteForce, Search::KdTree] {
                let unlimited =
                    dbscan_budgeted(&points, &p, search, UNLIMITED).expect("valid params");
                assert_eq!(cached(&points, &p, search, UNLIMITED), n);
                let budgets = [
                    NONE,
                    budget(0, 1),
                    budget(0, 10),
                    budget(0, 100),
                    budget(1, 0),
                    budget(4, 10),
                    budget(16, 0),
                    Budget::DEFAULT,
                ];
                for budget in budgets {
                    let got = dbscan_budgeted(&points, &p, search, budget).expect("valid params");
                    assert_eq!(
                        got, unlimited,
                        "round {round}, {search:?}, {budget:?}: {p:?}, {n} points"
                    );
                    let kept = cached(&points, &p, search, budget);
                    partial += usize::from(kept < n && unlimited.core[kept..].iter().any(|&c| c));
                    full += usize::from(kept == n && unlimited.n_clusters > 0);
                }
            }
            let default = dbscan(&points, &p).expect("valid params");
            assert_eq!(
                default,
                dbscan_budgeted(&points, &p, Search::BruteForce, NONE).expect("valid params")
            );
        }
        assert!(
            partial > 200 && full > 200,
            "both paths should be exercised ({partial} partial, {full} full)"
        );
    }

    #[test]
    fn a_dense_blob_overflows_the_default_budget() {
        // 3000 points within eps of each other: 3000 entries per point, over the default
        // 64 per point + 2²⁰ after ~360 points; the cache stops there, the rest is
        // queried again.
        let points = lattice_points(3000, 10, 0.001);
        let p = params(0.2, 4);
        let kept = cached(&points, &p, Search::KdTree, Budget::DEFAULT);
        assert!(kept > 0 && kept < points.len(), "kept {kept}");
        let got = dbscan(&points, &p).expect("valid params");
        assert_eq!(
            got,
            dbscan_budgeted(&points, &p, Search::KdTree, UNLIMITED).expect("valid params")
        );
        assert_eq!(
            (got.n_clusters, got.labels.iter().all(|&l| l == 0)),
            (1, true)
        );
    }

    #[test]
    fn the_fallback_core_test_rechecks_the_slack_shell() {
        // As in tests::points_just_beyond_eps_do_not_count, but with no cache, so that
        // the core flags come from the tree's min_pts-nearest shortcut.
        let eps = 0.5;
        let mut points = origin_in_a_ring_just_beyond(eps);
        let p = params(eps, 2);
        for budget in [NONE, UNLIMITED] {
            let got = dbscan_budgeted(&points, &p, Search::KdTree, budget).expect("valid params");
            assert!(!got.core[0] && got.labels[0] == NOISE, "{budget:?}");
        }
        points.push([0.0, 0.0, 0.25]);
        for budget in [NONE, UNLIMITED] {
            let got = dbscan_budgeted(&points, &p, Search::KdTree, budget).expect("valid params");
            assert!(got.core[0] && got.labels[0] == 0, "{budget:?}");
        }
    }
}
