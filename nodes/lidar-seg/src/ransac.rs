//! Ground removal by RANSAC plane fitting, constrained to planes whose normal is close to
//! a reference (PCL's `SACMODEL_PERPENDICULAR_PLANE`): a wall bigger than the ground is
//! not mistaken for it. Optionally refined by least squares on the inliers.

use nalgebra::{Matrix3, SymmetricEigen, U3, Vector3};
use rand::SeedableRng;
use rand::seq::index::sample;
use rand_chacha::ChaCha8Rng;

/// A struct with the fit's parameters, then the fields given: `RansacParams`, and
/// `ground-ransac`'s config, which adds its join buffer's size. Not the one flattened into
/// the other: serde's flatten would drop the key from config errors (`config.seed: …`)
/// and cannot deny unknown keys.
macro_rules! with_ransac_params {
    ($(#[$attr:meta])* pub struct $name:ident { $($(#[$f:meta])* pub $field:ident: $ty:ty,)* }) => {
        $(#[$attr])*
        pub struct $name {
            /// Inlier distance to the plane (m).
            pub max_distance: f32,
            /// Direction the ground's normal should have (any length > 0).
            pub reference_normal: [f32; 3],
            /// Largest angle between the plane's normal and `reference_normal` (degrees).
            pub max_angle_deg: f32,
            /// Hypotheses scored (samples outside the angle do not count; see
            /// [`fit_ground`](crate::ransac::fit_ground)).
            pub iterations: usize,
            pub seed: u64,
            /// Least-squares refit on the inliers of the best hypothesis.
            pub refine: bool,
            $($(#[$f])* pub $field: $ty,)*
        }
    };
}
pub(crate) use with_ransac_params;

with_ransac_params! {
    #[derive(Clone, Debug, PartialEq)]
    pub struct RansacParams {}
}

/// The plane `normal · p + offset = 0`, `normal` unit length and on the reference's side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub normal: [f32; 3],
    pub offset: f32,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct GroundFit {
    /// `None` when no acceptable plane was found (fewer than 3 points, all samples
    /// degenerate or too steep): then nothing is ground.
    pub plane: Option<Plane>,
    /// Per point of the input slice: within `max_distance` of the plane.
    pub is_ground: Vec<bool>,
    pub n_ground: usize,
}

/// Samples drawn at most, per hypothesis wanted: PCL's RANSAC gives up after the same
/// 10× when samples keep being invalid (degenerate or too steep).
const MAX_DRAWS_PER_ITERATION: usize = 10;

/// Collinear samples: a cross product below this (m², f64) has no direction.
const DEGENERATE_AREA: f64 = 1e-12;

/// Point coordinates in columns, so that scoring a hypothesis vectorises.
struct Columns {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
}

impl Columns {
    fn of(xyz: &[[f32; 3]]) -> Self {
        Columns {
            x: xyz.iter().map(|p| p[0]).collect(),
            y: xyz.iter().map(|p| p[1]).collect(),
            z: xyz.iter().map(|p| p[2]).collect(),
        }
    }

    /// Signed distances of all points: one pass over zipped columns, without bounds
    /// checks, which the compiler vectorises.
    fn distances<'a>(&'a self, plane: &Plane) -> impl Iterator<Item = f32> + 'a {
        let ([a, b, c], d) = (plane.normal, plane.offset);
        self.x
            .iter()
            .zip(&self.y)
            .zip(&self.z)
            .map(move |((x, y), z)| a * x + b * y + c * z + d)
    }

    /// Counted in u32 per chunk: with a usize counter the compiler scores 2 points per
    /// SSE instruction (64-bit lanes), with u32 4. Most of RANSAC's time is this loop.
    fn count_within(&self, plane: &Plane, max_distance: f32) -> usize {
        const CHUNK: usize = 1 << 20;
        let ([a, b, c], d) = (plane.normal, plane.offset);
        let chunks = self
            .x
            .chunks(CHUNK)
            .zip(self.y.chunks(CHUNK))
            .zip(self.z.chunks(CHUNK));
        chunks
            .map(|((x, y), z)| {
                let within =
                    x.iter().zip(y).zip(z).map(|((x, y), z)| {
                        ((a * x + b * y + c * z + d).abs() <= max_distance) as u32
                    });
                within.sum::<u32>() as usize
            })
            .sum()
    }

    fn within(&self, plane: &Plane, max_distance: f32) -> Vec<bool> {
        self.distances(plane)
            .map(|d| d.abs() <= max_distance)
            .collect()
    }
}

/// The plane of `normal` through `point`, if `normal` is within the angle of `reference`
/// (unit, f64). The normal is flipped to the reference's side: a plane has two.
fn accept(
    normal: Vector3<f64>,
    point: Vector3<f64>,
    reference: &Vector3<f64>,
    cos_max: f64,
) -> Option<Plane> {
    let length = normal.norm();
    if length.is_nan() || length <= 0.0 {
        return None;
    }
    let mut unit = normal / length;
    let cos = unit.dot(reference);
    if cos.abs() < cos_max {
        return None;
    }
    if cos < 0.0 {
        unit = -unit;
    }
    Some(Plane {
        normal: [unit.x as f32, unit.y as f32, unit.z as f32],
        offset: -unit.dot(&point) as f32,
    })
}

pub(crate) fn vector(p: &[f32; 3]) -> Vector3<f64> {
    Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

/// Eigen-decomposition of the covariance of some points (at least one), and their
/// centroid: the principal axes `least_squares` and the normals are taken from.
pub(crate) fn covariance_eigen(points: &[Vector3<f64>]) -> (SymmetricEigen<f64, U3>, Vector3<f64>) {
    let centroid = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
    let covariance = points
        .iter()
        .map(|p| (p - centroid) * (p - centroid).transpose())
        .sum::<Matrix3<f64>>();
    (SymmetricEigen::new(covariance), centroid)
}

/// Least-squares plane of some points: through their centroid, normal along the
/// smallest-eigenvalue eigenvector of their covariance; (normal, centroid), or none for
/// fewer than 3 points. Also `candidates`' ground plane.
pub(crate) fn least_squares<'a>(
    points: impl IntoIterator<Item = &'a [f32; 3]>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let chosen: Vec<Vector3<f64>> = points.into_iter().map(vector).collect();
    if chosen.len() < 3 {
        return None;
    }
    let (eigen, centroid) = covariance_eigen(&chosen);
    let smallest = eigen.eigenvalues.imin();
    Some((eigen.eigenvectors.column(smallest).into_owned(), centroid))
}

/// Fit the ground plane of `xyz` (finite points). Each draw samples 3 distinct points
/// (seeded, so the same input gives the same plane); degenerate or too-steep samples are
/// redrawn, up to `10 × iterations` draws in all. The hypothesis with most inliers wins
/// (the first on ties); with `refine` its inliers are refit by least squares, kept if the
/// refit is still within the angle, and the inliers recounted.
pub fn fit_ground(xyz: &[[f32; 3]], params: &RansacParams) -> GroundFit {
    let n = xyz.len();
    let reference = vector(&params.reference_normal).normalize();
    let cos_max = (params.max_angle_deg as f64).to_radians().cos();
    if n < 3 || !reference.iter().all(|c| c.is_finite()) {
        return GroundFit {
            plane: None,
            is_ground: vec![false; n],
            n_ground: 0,
        };
    }
    let columns = Columns::of(xyz);
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut best: Option<(usize, Plane)> = None;
    let (mut scored, mut draws) = (0, 0);
    while scored < params.iterations
        && draws < params.iterations.saturating_mul(MAX_DRAWS_PER_ITERATION)
    {
        draws += 1;
        let picked = sample(&mut rng, n, 3);
        let [a, b, c] = [0, 1, 2].map(|k| vector(&xyz[picked.index(k)]));
        let normal = (b - a).cross(&(c - a));
        if normal.norm() < DEGENERATE_AREA {
            continue;
        }
        let Some(plane) = accept(normal, a, &reference, cos_max) else {
            continue;
        };
        scored += 1;
        let count = columns.count_within(&plane, params.max_distance);
        if best.is_none_or(|(most, _)| count > most) {
            best = Some((count, plane));
        }
    }
    let Some((_, mut plane)) = best else {
        return GroundFit {
            plane: None,
            is_ground: vec![false; n],
            n_ground: 0,
        };
    };
    let mut is_ground = columns.within(&plane, params.max_distance);
    if params.refine {
        let inliers = xyz.iter().zip(&is_ground).filter(|(_, g)| **g);
        let refit = least_squares(inliers.map(|(p, _)| p))
            .and_then(|(normal, centroid)| accept(normal, centroid, &reference, cos_max));
        if let Some(refined) = refit {
            plane = refined;
            is_ground = columns.within(&plane, params.max_distance);
        }
    }
    let n_ground = is_ground.iter().filter(|g| **g).count();
    GroundFit {
        plane: Some(plane),
        is_ground,
        n_ground,
    }
}
