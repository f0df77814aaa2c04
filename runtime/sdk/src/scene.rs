//! The graph's `scene:` block: the space objects can be in, in the pipeline frame. One block
//! that every node declaring a `scene` config key reads (denoise's gate, the tracker's
//! area), so a real room is described once, not as two sets of the simulated hall's numbers.
//!
//! The runtime copies the graph's top-level `scene:` into the config of every node whose
//! kind lists a `scene` key, unless that node sets its own.

use crate::NodeError;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    /// [min, max] metres in the pipeline frame (x right, y forward, z up from the floor).
    pub x: [f32; 2],
    pub y: [f32; 2],
    pub z: [f32; 2],
}

impl Default for Scene {
    /// radar-sim's hall: the sensor at the origin looking along +y into a 5 m × 7 m area,
    /// side walls at x = ±3, 0.5 m margin beyond the far edge.
    fn default() -> Self {
        Scene {
            x: [-3.0, 3.0],
            y: [0.0, 7.5],
            z: [-0.05, 3.5],
        }
    }
}

impl Scene {
    pub const DOCS: (&'static str, &'static str) = (
        "scene",
        "the space objects can be in: {x: [min, max], y: [min, max], z: [min, max]} metres; \
         unset: the graph's top-level `scene:`, else the simulated hall",
    );

    /// For nodes that also have an older own key (`area`, the gate box): the scene wins.
    pub const DOCS_OVERRIDING_AREA: (&'static str, &'static str) = (
        "scene",
        "{x: [min, max], y: [min, max], z: [min, max]} m; the graph's top-level `scene:` fills it in; \
         when set, it replaces this node's own area / gate box",
    );

    pub fn check(&self, prefix: &str) -> Result<(), NodeError> {
        for (axis, [lo, hi]) in [("x", self.x), ("y", self.y), ("z", self.z)] {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(NodeError::new(format!(
                    "{prefix}.{axis}: must be [min, max] with finite min < max, got [{lo}, {hi}]"
                )));
            }
        }
        Ok(())
    }

    pub fn contains(&self, x: f32, y: f32, z: f32) -> bool {
        let inside = |v: f32, [lo, hi]: [f32; 2]| (lo..=hi).contains(&v);
        inside(x, self.x) && inside(y, self.y) && inside(z, self.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_are_checked_with_the_key() {
        let bad = Scene {
            y: [5.0, 1.0],
            ..Scene::default()
        };
        assert_eq!(
            bad.check("config.scene").unwrap_err().0,
            "config.scene.y: must be [min, max] with finite min < max, got [5, 1]"
        );
        assert!(Scene::default().check("scene").is_ok());
        assert!(Scene::default().contains(0.0, 3.0, 1.0));
        assert!(!Scene::default().contains(3.5, 3.0, 1.0));
    }
}
