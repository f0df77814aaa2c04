//! One object, one detection. A real board often splits a person into a torso cluster and
//! a raised-arm cluster whose centres are 0.5–0.9 m apart in x/y, beyond Dynamic-DBSCAN's
//! ω = 0.47 m centroid merge (MARS subject 1: two Human detections in 8 % of frames, most
//! of them an arm beside the body). Clustering cannot join them without also joining a
//! person and a drone beside them; after classification the class says which pairs are
//! one object. Detections of one class whose centres lie within that class's distance in
//! x/y become one: placed at the point-weighted mean of their centres (so a 3-point arm
//! moves a 20-point torso little), boxed by the union of their boxes, with the highest
//! score and the cluster id of the largest part.

use runtime_sdk::schemas::{Class, Detection};
use serde::{Deserialize, Serialize};

/// Per detected class, the x/y distance (m) within which two detections of that class are
/// one object; 0: never merged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MergeDistance {
    pub human: f32,
    pub drone: f32,
    pub other: f32,
}

impl Default for MergeDistance {
    /// Humans at 0.9 m, chosen on MARS subject 1 (the training recording): its split pairs
    /// lie 0.48–0.74 m apart (10th–90th percentile), and frames with exactly one Human
    /// detection rise from 80.4 % (off) to 87.3 % at 0.7 m and 88.6 % at 0.9 m, then
    /// level off (88.7 % at 1.1 m); the smallest distance of the plateau keeps two people
    /// apart as long as possible. Drones and the rest are left as clustered.
    fn default() -> Self {
        MergeDistance {
            human: 0.9,
            drone: 0.0,
            other: 0.0,
        }
    }
}

impl MergeDistance {
    pub fn of(&self, class: Class) -> f32 {
        match class {
            Class::Human => self.human,
            Class::Drone => self.drone,
            _ => self.other,
        }
    }

    pub fn check(&self) -> Result<(), String> {
        for (key, v) in [
            ("human", self.human),
            ("drone", self.drone),
            ("other", self.other),
        ] {
            if !(v.is_finite() && (0.0..=5.0).contains(&v)) {
                return Err(format!(
                    "config.merge.{key}: must be a distance in 0–5 m (0: off), got {v}"
                ));
            }
        }
        Ok(())
    }
}

/// Merges, in place, the detections of a class that lie within its distance of one
/// another, repeatedly (a merged centre may then reach a third part). `points[i]` weighs detection
/// `i` (its cluster's point count; values ≤ 0 count as 1). Returns how many detections
/// were absorbed. The survivors keep their order.
pub fn merge_nearby(
    detections: &mut Vec<Detection>,
    points: &mut Vec<f32>,
    rules: &MergeDistance,
) -> usize {
    debug_assert_eq!(detections.len(), points.len());
    for w in points.iter_mut() {
        if !(w.is_finite() && *w > 0.0) {
            *w = 1.0;
        }
    }
    let before = detections.len();
    // Frames hold a handful of detections: repeat the pairwise pass until nothing merges.
    'again: loop {
        for i in 0..detections.len() {
            let limit = rules.of(detections[i].class);
            if limit <= 0.0 {
                continue;
            }
            for j in i + 1..detections.len() {
                let (a, b) = (&detections[i], &detections[j]);
                let d = (a.position[0] - b.position[0]).hypot(a.position[1] - b.position[1]);
                if b.class == a.class && d <= limit {
                    let b = detections.remove(j);
                    let wb = points.remove(j);
                    absorb(&mut detections[i], &mut points[i], &b, wb);
                    continue 'again;
                }
            }
        }
        break;
    }
    before - detections.len()
}

fn absorb(a: &mut Detection, wa: &mut f32, b: &Detection, wb: f32) {
    let w = *wa + wb;
    let mut lo = [0f32; 3];
    let mut hi = [0f32; 3];
    for k in 0..3 {
        lo[k] = (a.position[k] - a.extent[k] / 2.0).min(b.position[k] - b.extent[k] / 2.0);
        hi[k] = (a.position[k] + a.extent[k] / 2.0).max(b.position[k] + b.extent[k] / 2.0);
    }
    let position = std::array::from_fn(|k| (a.position[k] * *wa + b.position[k] * wb) / w);
    a.extent = std::array::from_fn(|k| hi[k] - lo[k]);
    a.position = position;
    a.score = a.score.max(b.score);
    if wb > *wa {
        a.cluster_id = b.cluster_id;
    }
    *wa = w;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn det(id: i32, class: Class, x: f32, y: f32) -> Detection {
        Detection {
            cluster_id: id,
            class,
            score: 0.5 + id as f32 / 10.0,
            position: [x, y, 1.0],
            extent: [0.2, 0.2, 1.0],
        }
    }

    #[test]
    fn an_arm_beside_the_torso_joins_it_at_the_point_weighted_centre() {
        let mut d = vec![
            det(0, Class::Human, 0.0, 2.0),
            det(1, Class::Human, 0.8, 2.0),
        ];
        let mut w = vec![30.0, 10.0];
        assert_eq!(merge_nearby(&mut d, &mut w, &MergeDistance::default()), 1);
        assert_eq!(d.len(), 1);
        assert!((d[0].position[0] - 0.2).abs() < 1e-6, "{:?}", d[0].position);
        assert_eq!(d[0].cluster_id, 0, "the larger part's id");
        assert!(
            (d[0].extent[0] - 1.0).abs() < 1e-6,
            "union of the boxes: {:?}",
            d[0].extent
        );
        assert_eq!(d[0].score, 0.6, "the higher score");
        assert_eq!(w, vec![40.0]);
    }

    #[test]
    fn other_classes_people_apart_and_a_person_beside_a_drone_stay_separate() {
        let mut d = vec![
            det(0, Class::Human, 0.0, 2.0),
            det(1, Class::Drone, 0.3, 2.0),
            det(2, Class::Human, 1.5, 2.0),
            det(3, Class::Drone, 0.5, 2.1),
        ];
        let mut w = vec![10.0; 4];
        assert_eq!(
            merge_nearby(&mut d, &mut w, &MergeDistance::default()),
            0,
            "drones are not merged by default"
        );
        assert_eq!(d.len(), 4);
        let rules = MergeDistance {
            human: 0.0,
            drone: 0.5,
            other: 0.0,
        };
        assert_eq!(merge_nearby(&mut d, &mut w, &rules), 1);
        assert_eq!(
            d.iter().map(|d| d.cluster_id).collect::<Vec<_>>(),
            vec![0, 1, 2]
        );
    }

    #[test]
    fn a_chain_of_parts_becomes_one_and_bad_weights_count_as_one() {
        let mut d = vec![
            det(0, Class::Human, 0.0, 2.0),
            det(1, Class::Human, 1.1, 2.0),
            det(2, Class::Human, 0.6, 2.0),
        ];
        let mut w = vec![0.0, f32::NAN, -3.0];
        assert_eq!(merge_nearby(&mut d, &mut w, &MergeDistance::default()), 2);
        assert!(
            (d[0].position[0] - 1.7 / 3.0).abs() < 1e-5,
            "{:?}",
            d[0].position
        );
        assert_eq!(w, vec![3.0]);
    }

    #[test]
    fn bad_distances_are_refused_with_the_key() {
        let e = MergeDistance {
            human: -1.0,
            ..Default::default()
        }
        .check()
        .unwrap_err();
        assert!(e.contains("config.merge.human") && e.contains("-1"), "{e}");
        let e = MergeDistance {
            drone: f32::NAN,
            ..Default::default()
        }
        .check()
        .unwrap_err();
        assert!(e.contains("config.merge.drone"), "{e}");
        assert!(MergeDistance::default().check().is_ok());
    }
}
