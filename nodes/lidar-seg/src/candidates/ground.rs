//! Ground heights under a cluster from the frame's ground points: cell means near it,
//! else a least-squares plane.

use crate::ransac::least_squares;
use std::cell::OnceCell;
use std::collections::HashMap;

/// Ground heights from the ground points of one frame.
pub struct GroundModel<'a> {
    cell: f32,
    cells: HashMap<(i32, i32), (f64, u32)>,
    points: &'a [[f32; 3]],
    /// The least-squares plane through all ground points (ransac's fit), fitted only when
    /// a cluster has no ground cell near: most frames never need it.
    plane: OnceCell<Option<[f64; 3]>>,
}

impl<'a> GroundModel<'a> {
    pub fn new(ground: &'a [[f32; 3]], cell: f32) -> GroundModel<'a> {
        let mut cells: HashMap<(i32, i32), (f64, u32)> = HashMap::new();
        for p in ground {
            let entry = cells.entry(cell_of(p[0], p[1], cell)).or_default();
            entry.0 += p[2] as f64;
            entry.1 += 1;
        }
        GroundModel {
            cell,
            cells,
            points: ground,
            plane: OnceCell::new(),
        }
    }

    /// The ground height at (x, y): cells within `radius`, else the plane, else none.
    pub fn height_at(&self, x: f32, y: f32, radius: f32) -> Option<f32> {
        let reach = (radius / self.cell).ceil() as i32;
        let (cx, cy) = cell_of(x, y, self.cell);
        let (mut sum, mut count) = (0f64, 0u64);
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                let key = (cx.saturating_add(dx), cy.saturating_add(dy));
                let Some(&(s, n)) = self.cells.get(&key) else {
                    continue;
                };
                let centre = [
                    (key.0 as f32 + 0.5) * self.cell,
                    (key.1 as f32 + 0.5) * self.cell,
                ];
                if (centre[0] - x).hypot(centre[1] - y) <= radius + 0.71 * self.cell {
                    sum += s;
                    count += n as u64;
                }
            }
        }
        if count > 0 {
            return Some((sum / count as f64) as f32);
        }
        self.plane
            .get_or_init(|| height_plane(self.points))
            .map(|[a, b, c]| (a * x as f64 + b * y as f64 + c) as f32)
    }
}

/// The ground plane as z = a·x + b·y + c, or none for fewer than 3 points or a plane too
/// steep to give a height (a vertical normal component below 1e-6).
fn height_plane(points: &[[f32; 3]]) -> Option<[f64; 3]> {
    let (n, centroid) = least_squares(points)?;
    (n.z.abs() > 1e-6).then(|| {
        let (a, b) = (-n.x / n.z, -n.y / n.z);
        [a, b, centroid.z - a * centroid.x - b * centroid.y]
    })
}

fn cell_of(x: f32, y: f32, cell: f32) -> (i32, i32) {
    // `as` saturates: far or huge coordinates land in the edge cells, never panic.
    ((x / cell).floor() as i32, (y / cell).floor() as i32)
}
