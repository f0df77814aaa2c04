//! Stage 1: an axis-aligned box and an optional range shell. Bounds are inclusive.

use runtime_sdk::schemas::Point;

/// Every field finite. A NaN doppler or power would poison the clutter test and the
/// voxel means as surely as a NaN position poisons distances, so all five count.
pub fn is_finite(p: &Point) -> bool {
    [p.x, p.y, p.z, p.v, p.power].iter().all(|c| c.is_finite())
}

#[derive(Clone, Debug, PartialEq)]
pub struct Gate {
    pub min: [f32; 3],
    pub max: [f32; 3],
    /// `(range_min, range_max)`, range measured from the coordinate origin.
    pub range: Option<(f32, f32)>,
}

impl Gate {
    /// Whether a (finite) point lies inside the box and, if set, the range shell.
    pub fn keeps(&self, p: &Point) -> bool {
        let inside = [p.x, p.y, p.z]
            .iter()
            .enumerate()
            .all(|(axis, &c)| self.min[axis] <= c && c <= self.max[axis]);
        inside
            && self.range.is_none_or(|(low, high)| {
                // f64: squaring a coordinate of 1e20 in f32 would overflow to infinity.
                let (x, y, z) = (p.x as f64, p.y as f64, p.z as f64);
                let range = (x * x + y * y + z * z).sqrt();
                low as f64 <= range && range <= high as f64
            })
    }
}
