//! GOSPA, the generalised optimal sub-pattern assignment metric (Rahmathullah, García-
//! Fernández & Svensson 2017), with α = 2, for one frame:
//!
//! GOSPA^p = min over assignments γ of Σ_{(i,j)∈γ} d(x_i, y_j)^p + c^p/2 · (#missed + #false)
//!
//! where only pairs closer than `c` are worth assigning (a pair at ≥ c costs c^p either
//! way, as one missed plus one false object).

use crate::assign::{self, SCALE};
use crate::frame::Distances;
use serde::Serialize;

/// One frame's GOSPA. `total` is in metres; the parts are its decomposition **in units of
/// GOSPA^p** (m² for p = 2): `localisation + missed + false_ = total^p`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Gospa {
    pub total: f64,
    /// Σ d^p over the assigned pairs (d < c).
    pub localisation: f64,
    /// c^p/2 per truth object left unassigned.
    pub missed: f64,
    /// c^p/2 per track left unassigned.
    pub false_: f64,
    pub n_missed: usize,
    pub n_false: usize,
}

/// GOSPA of the truth objects (rows of `d`) against the tracks (columns).
pub fn gospa(d: &Distances, c: f64, p: f64) -> Gospa {
    let cost = |i: usize, j: usize| d.get(i, j).min(c).powf(p);
    let cp = c.powf(p);
    // Maximise Σ (c^p − min(d, c)^p), i.e. minimise Σ min(d, c)^p over a full assignment;
    // pairs at ≥ c have weight 0 and are turned into missed + false below.
    let weight = |i: usize, j: usize| SCALE - assign::scaled(cost(i, j), cp);
    let mut g = Gospa::default();
    let mut hyp_used = vec![false; d.cols];
    for (i, j) in assign::max_weight(d.rows, d.cols, weight)
        .into_iter()
        .enumerate()
    {
        match j {
            Some(j) if d.get(i, j) < c => {
                g.localisation += d.get(i, j).powf(p);
                hyp_used[j] = true;
            }
            _ => g.n_missed += 1,
        }
    }
    g.n_false = hyp_used.iter().filter(|&&u| !u).count();
    g.missed = cp / 2.0 * g.n_missed as f64;
    g.false_ = cp / 2.0 * g.n_false as f64;
    g.total = (g.localisation + g.missed + g.false_).powf(1.0 / p);
    g
}

/// Sums of per-frame GOSPA over a group of frames, for means.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct GospaSums {
    pub total: f64,
    pub localisation: f64,
    pub missed: f64,
    pub false_: f64,
}

runtime_sdk::add_up!(GospaSums {
    total,
    localisation,
    missed,
    false_,
});

impl GospaSums {
    /// Adds one frame's GOSPA.
    pub fn push(&mut self, g: &Gospa) {
        self.add(&GospaSums {
            total: g.total,
            localisation: g.localisation,
            missed: g.missed,
            false_: g.false_,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::frame_xy;

    fn g(truth: &[(u32, f64, f64)], hyps: &[(u32, f64, f64)]) -> Gospa {
        gospa(&frame_xy(truth, hyps).distances(2), 1.0, 2.0)
    }

    #[test]
    fn perfect_and_empty_frames_are_zero() {
        assert_eq!(g(&[(1, 3.0, 4.0)], &[(7, 3.0, 4.0)]), Gospa::default());
        assert_eq!(g(&[], &[]), Gospa::default());
    }

    #[test]
    fn a_missed_object_and_a_false_track() {
        // Object at 0, track 5 m away (≥ c = 1): nothing worth assigning. One missed and
        // one false, each c^p/2 = 1²/2 = 0.5; GOSPA = √(0.5 + 0.5) = 1.
        let r = g(&[(1, 0.0, 0.0)], &[(2, 5.0, 0.0)]);
        assert_eq!(
            (r.localisation, r.missed, r.false_, r.n_missed, r.n_false),
            (0.0, 0.5, 0.5, 1, 1)
        );
        assert_eq!(r.total, 1.0);
        // Only a missed object: GOSPA = √0.5; only a false track: the same.
        let r = g(&[(1, 0.0, 0.0)], &[]);
        assert_eq!((r.missed, r.false_, r.total), (0.5, 0.0, 0.5f64.sqrt()));
        let r = g(&[], &[(1, 0.0, 0.0)]);
        assert_eq!((r.missed, r.false_, r.total), (0.0, 0.5, 0.5f64.sqrt()));
    }

    #[test]
    fn localisation_and_the_optimal_assignment() {
        // Objects at 0 and 2, tracks at 0.3 and 1.6 (x): assigned 0.3↔0 and 1.6↔2
        // (0.09 + 0.16 = 0.25, better than any alternative); one more track at 9 is false:
        // GOSPA² = 0.25 + 0.5 → GOSPA = √0.75. The gate plays no part: 0.6 m is localisation.
        let r = g(
            &[(1, 0.0, 0.0), (2, 2.0, 0.0)],
            &[(1, 0.3, 0.0), (2, 1.6, 0.0), (3, 9.0, 0.0)],
        );
        assert!((r.localisation - 0.25).abs() < 1e-12);
        assert_eq!((r.missed, r.false_, r.n_false), (0.0, 0.5, 1));
        assert!((r.total - 0.75f64.sqrt()).abs() < 1e-12);
        let r = g(&[(1, 0.0, 0.0)], &[(1, 0.6, 0.0)]);
        assert!((r.localisation - 0.36).abs() < 1e-12 && (r.total - 0.6).abs() < 1e-12);
    }

    #[test]
    fn more_objects_than_tracks() {
        // Three objects, one track on the middle one (0.2 off): 0.04 + 2 × 0.5 missed.
        let r = g(
            &[(1, 0.0, 0.0), (2, 5.0, 0.0), (3, 10.0, 0.0)],
            &[(1, 5.2, 0.0)],
        );
        assert_eq!((r.n_missed, r.n_false), (2, 0));
        assert!((r.total - 1.04f64.sqrt()).abs() < 1e-12);
    }
}
