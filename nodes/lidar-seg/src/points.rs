//! What every algorithm here needs from a cloud: the positions of its finite points.
//!
//! Non-finite points (any of x, y, z, v, power NaN or ±∞) are dropped, never an error:
//! a LiDAR driver marks missing returns that way. Every algorithm takes [`Finite`] and
//! reports per *input* index, so the dropped points keep their place in the labels.

use runtime_sdk::schemas::Point;

pub fn is_finite(p: &Point) -> bool {
    [p.x, p.y, p.z, p.v, p.power].iter().all(|c| c.is_finite())
}

/// The finite points of a cloud, in input order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Finite {
    pub xyz: Vec<[f32; 3]>,
    /// `index[k]` is the input index of `xyz[k]`.
    pub index: Vec<usize>,
    /// Input length, finite or not.
    pub n_input: usize,
}

impl Finite {
    pub fn of(points: &[Point]) -> Self {
        let mut finite = Finite {
            n_input: points.len(),
            ..Finite::default()
        };
        for (i, p) in points.iter().enumerate().filter(|(_, p)| is_finite(p)) {
            finite.xyz.push([p.x, p.y, p.z]);
            finite.index.push(i);
        }
        finite
    }

    pub fn dropped(&self) -> usize {
        self.n_input - self.xyz.len()
    }

    /// Per-finite-point labels spread to input order; dropped points get `fill`.
    pub fn to_input<T: Copy>(&self, values: &[T], fill: T) -> Vec<T> {
        let mut out = vec![fill; self.n_input];
        for (&i, &v) in self.index.iter().zip(values) {
            out[i] = v;
        }
        out
    }
}

pub fn squared_distance(a: &[f32; 3], b: &[f32; 3]) -> f32 {
    let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    dx * dx + dy * dy + dz * dz
}
