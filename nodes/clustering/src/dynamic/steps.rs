//! Steps 2 and 3: move eps up (until clustered points outnumber noise) or down (to split
//! a tall cloud), re-running exact DBSCAN each time. Both loops are bounded.
//!
//! The k-th candidate eps is computed as `start ± k · step` rather than accumulated, so
//! f32 rounding cannot add an extra step or miss a bound; bounds are compared with a
//! tolerance of [`BOUND_TOLERANCE`] and the result clamped onto the bound.

use super::params::{DynamicDbscanParams, HeightOf};
use crate::dbscan::{Clustering, dbscan};

const BOUND_TOLERANCE: f32 = 1.0e-6;

/// One DBSCAN run and the eps it used.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub eps: f32,
    pub clustering: Clustering,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Adjusted {
    pub run: Run,
    /// Re-runs after the first.
    pub steps: usize,
    /// Step 3 only: lowering failed to reach 2 clusters and the input run was kept.
    pub reverted: bool,
}

pub fn run(points: &[[f32; 3]], params: &DynamicDbscanParams, eps: f32) -> Result<Run, String> {
    Ok(Run {
        eps,
        clustering: dbscan(points, &params.dbscan(eps))?,
    })
}

/// Clustered versus noise among the *finite* points: a non-finite point is noise at any
/// eps, so counting it would only push eps up for nothing.
fn clustered_outnumber_noise(points: &[[f32; 3]], clustering: &Clustering) -> bool {
    let finite = points
        .iter()
        .zip(&clustering.labels)
        .filter(|(p, _)| p.iter().all(|c| c.is_finite()));
    let (clustered, noise) = finite.fold((0usize, 0usize), |(c, n), (_, &l)| {
        if l >= 0 { (c + 1, n) } else { (c, n + 1) }
    });
    clustered > noise
}

/// Step 2: from `start`, raise eps by `eps_step_up` while noise ≥ clustered points, at
/// most `max_raise_steps` times; the last step may be shortened to land on `eps_high`.
pub fn raise(
    points: &[[f32; 3]],
    params: &DynamicDbscanParams,
    start: f32,
) -> Result<Adjusted, String> {
    let mut current = run(points, params, start)?;
    let mut steps = 0;
    while steps < params.max_raise_steps && !clustered_outnumber_noise(points, &current.clustering)
    {
        let next = (start + (steps + 1) as f32 * params.eps_step_up).min(params.eps_high);
        if next <= current.eps {
            break; // no progress: at eps_high (or a step below f32 resolution)
        }
        current = run(points, params, next)?;
        steps += 1;
    }
    Ok(Adjusted {
        run: current,
        steps,
        reverted: false,
    })
}

/// The cloud's height `max z − min z` over finite points (real z, not z-scaled: `z_h` is
/// a physical height); 0 for fewer than one finite point.
pub fn height(points: &[[f32; 3]]) -> f32 {
    let zs = points
        .iter()
        .filter(|p| p.iter().all(|c| c.is_finite()))
        .map(|p| p[2]);
    let (low, high) = zs.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), z| {
        (lo.min(z), hi.max(z))
    });
    if high >= low { high - low } else { 0.0 }
}

/// The height step 3 compares with `z_h`: of the whole cloud ([`height`]) or, with
/// [`HeightOf::Clustered`], of the points `clustering` put in a cluster (0 if none).
pub fn height_for(points: &[[f32; 3]], clustering: &Clustering, of: HeightOf) -> f32 {
    match of {
        HeightOf::Cloud => height(points),
        HeightOf::Clustered => {
            let clustered: Vec<[f32; 3]> = points
                .iter()
                .zip(&clustering.labels)
                .filter(|(_, l)| **l >= 0)
                .map(|(p, _)| *p)
                .collect();
            height(&clustered)
        }
    }
}

/// Step 3: when `height > z_h` and there are fewer than 2 clusters, lower eps by
/// `delta_e` while `eps − delta_e ≥ eps_low` and clusters < 2. If that never yields 2
/// clusters, the input run is kept (`reverted`): shrinking eps until a person shatters
/// into noise would lose the one object the frame has.
pub fn lower(
    points: &[[f32; 3]],
    params: &DynamicDbscanParams,
    input: Run,
    height: f32,
) -> Result<Adjusted, String> {
    if height <= params.z_h || input.clustering.n_clusters >= 2 {
        return Ok(Adjusted {
            run: input,
            steps: 0,
            reverted: false,
        });
    }
    let start = input.eps;
    let mut steps = 0;
    loop {
        let next = start - (steps + 1) as f32 * params.delta_e;
        if next < params.eps_low - BOUND_TOLERANCE {
            break;
        }
        let current = run(points, params, next.max(params.eps_low))?;
        steps += 1;
        if current.clustering.n_clusters >= 2 {
            return Ok(Adjusted {
                run: current,
                steps,
                reverted: false,
            });
        }
    }
    Ok(Adjusted {
        run: input,
        steps,
        reverted: steps > 0,
    })
}
