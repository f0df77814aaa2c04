//! Cluster geometry every point-cloud node needs: the centroid and bounds of a set of
//! points, and the major axis of its horizontal footprint.

/// Centroid (f64 sums) and axis-aligned bounds of some points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub mean: [f64; 3],
    pub lo: [f32; 3],
    pub hi: [f32; 3],
}

impl Bounds {
    /// None for no points.
    pub fn of(points: &[[f32; 3]]) -> Option<Bounds> {
        if points.is_empty() {
            return None;
        }
        let mut sum = [0f64; 3];
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for p in points {
            for k in 0..3 {
                sum[k] += p[k] as f64;
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let n = points.len() as f64;
        Some(Bounds {
            mean: sum.map(|s| s / n),
            lo,
            hi,
        })
    }

    /// Size along x, y, z.
    pub fn extent(&self) -> [f32; 3] {
        [0, 1, 2].map(|k| self.hi[k] - self.lo[k])
    }
}

/// Unit vector of the major axis of the points' XY covariance about `mean` (closed form
/// for a 2 × 2 symmetric matrix). Its sign is arbitrary; a round footprint gives +x.
pub fn principal_axis_xy(points: &[[f32; 3]], mean: [f64; 3]) -> [f64; 2] {
    let (mut sxx, mut syy, mut sxy) = (0f64, 0f64, 0f64);
    for p in points {
        let (dx, dy) = (p[0] as f64 - mean[0], p[1] as f64 - mean[1]);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    [angle.cos(), angle.sin()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_and_the_major_axis_of_a_diagonal_line() {
        let line: Vec<[f32; 3]> = (0..11)
            .map(|i| [i as f32, i as f32, 0.5 * i as f32])
            .collect();
        let b = Bounds::of(&line).unwrap();
        assert_eq!((b.mean, b.extent()), ([5.0, 5.0, 2.5], [10.0, 10.0, 5.0]));
        let u = principal_axis_xy(&line, b.mean);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!(
            (u[0].abs() - s).abs() < 1e-9 && (u[1].abs() - s).abs() < 1e-9 && u[0] * u[1] > 0.0
        );
        assert_eq!(Bounds::of(&[]), None);
        assert_eq!(
            principal_axis_xy(&[[1.0, 1.0, 0.0]], [1.0, 1.0, 0.0]),
            [1.0, 0.0]
        );
    }
}
