//! The scenario catalogue: the paper's 210 scenes plus multi-object scenes.
//!
//! 210 = 7 scene types × 3 variants × 5 paths × 2 speeds:
//! - scene types: `human`, `drone`, and a human with a drone `front` of it (nearer the
//!   radar), `behind` it, to its `left` (−x), `right` (+x) or directly `above` it;
//! - variants: walker 1–3 (1.62 / 1.76 / 1.90 m) for `human`, drone 1–3 (0.1 / 0.3 / 0.5 m
//!   span) for `drone`, pair 1–3 (walker i with drone i) for the pairs, which also sets the
//!   spacing: 1 / 2 / 3 m for front/behind/left/right, a 0.3 / 0.75 / 1.2 m gap between
//!   head and drone for `above`;
//! - paths: straight-x, straight-y, diagonal-up, diagonal-down, circle;
//! - speeds: `slow` / `fast` = 4.5 / 6 km/h for walkers, 5 / 10 km/h for lone drones,
//!   5 / 6 km/h for pairs (the drone keeps its place relative to the walker).
//!
//! Names read `<type>-<variant>-<path>-<speed>`, e.g. `above-p2-circle-slow`. Index order
//! is type, variant, path, speed (so index 0 is `human-w1-straight-x-slow`). After the 210
//! come `multi-00` … `multi-09`: two walkers and two drones on different paths.

use crate::path::{Path, PathKind};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneType {
    Human,
    Drone,
    Front,
    Behind,
    Left,
    Right,
    Above,
    Multi,
}

impl SceneType {
    pub const PAPER: [SceneType; 7] = [
        SceneType::Human,
        SceneType::Drone,
        SceneType::Front,
        SceneType::Behind,
        SceneType::Left,
        SceneType::Right,
        SceneType::Above,
    ];

    pub fn name(self) -> &'static str {
        match self {
            SceneType::Human => "human",
            SceneType::Drone => "drone",
            SceneType::Front => "front",
            SceneType::Behind => "behind",
            SceneType::Left => "left",
            SceneType::Right => "right",
            SceneType::Above => "above",
            SceneType::Multi => "multi",
        }
    }
}

/// What an object in a scene is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ObjectKind {
    Walker(usize),
    /// Drone model and flying altitude (centre height, m).
    Drone(usize, f32),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectSpec {
    pub kind: ObjectKind,
    pub path: Path,
    /// For a drone above a walker: fly at the walker's head height plus this gap.
    pub above_walker: Option<(usize, f32)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub index: usize,
    pub name: String,
    pub scene: SceneType,
    pub objects: Vec<ObjectSpec>,
}

pub const N_PAPER: usize = 210;
pub const N_MULTI: usize = 10;

const KMH: f32 = 1.0 / 3.6;

fn path(kind: PathKind, speed: f32, phase: f32, offset: [f32; 2]) -> Path {
    Path {
        kind,
        speed,
        phase,
        offset,
    }
}

/// Shift of the walker's path that centres the pair on the nominal path: the walker
/// goes half the offset one way, the drone half the other.
fn shift_for(offset: [f32; 2]) -> [f32; 2] {
    [-offset[0] / 2.0, -offset[1] / 2.0]
}

fn paper(index: usize) -> Scenario {
    let speed_i = index % 2;
    let path_i = (index / 2) % 5;
    let variant = (index / 10) % 3;
    let scene = SceneType::PAPER[index / 30];
    let kind = PathKind::ALL[path_i];
    let slow = speed_i == 0;
    let phase = (index as f32 * 0.137).fract();
    let mut objects = Vec::new();
    let prefix = match scene {
        SceneType::Human => 'w',
        SceneType::Drone => 'd',
        _ => 'p',
    };
    match scene {
        SceneType::Human => {
            let v = if slow { 4.5 } else { 6.0 } * KMH;
            objects.push(ObjectSpec {
                kind: ObjectKind::Walker(variant),
                path: path(kind, v, phase, [0.0, 0.0]),
                above_walker: None,
            });
        }
        SceneType::Drone => {
            let v = if slow { 5.0 } else { 10.0 } * KMH;
            let altitude = [1.2, 1.8, 2.4][variant];
            objects.push(ObjectSpec {
                kind: ObjectKind::Drone(variant, altitude),
                path: path(kind, v, phase, [0.0, 0.0]),
                above_walker: None,
            });
        }
        _ => {
            let v = if slow { 5.0 } else { 6.0 } * KMH;
            let spacing = [1.0, 2.0, 3.0][variant];
            let offset = match scene {
                SceneType::Front => [0.0, -spacing],
                SceneType::Behind => [0.0, spacing],
                SceneType::Left => [-spacing, 0.0],
                SceneType::Right => [spacing, 0.0],
                _ => [0.0, 0.0],
            };
            // Shrink the offset on paths that leave no room for it (e.g. behind on straight-y).
            let offset = fit_offset(kind, offset);
            let base = shift_for(offset);
            let walker = path(kind, v, phase, base);
            let drone = path(kind, v, phase, [base[0] + offset[0], base[1] + offset[1]]);
            objects.push(ObjectSpec {
                kind: ObjectKind::Walker(variant),
                path: walker,
                above_walker: None,
            });
            let above = (scene == SceneType::Above).then_some((variant, [0.3, 0.75, 1.2][variant]));
            let altitude = [1.4, 1.9, 2.4][variant];
            objects.push(ObjectSpec {
                kind: ObjectKind::Drone(variant, altitude),
                path: drone,
                above_walker: above,
            });
        }
    }
    let name = format!(
        "{}-{prefix}{}-{}-{}",
        scene.name(),
        variant + 1,
        kind.name(),
        if slow { "slow" } else { "fast" }
    );
    Scenario {
        index,
        name,
        scene,
        objects,
    }
}

/// Largest part of `offset` (up to all of it) that keeps both objects of the pair inside
/// x ∈ [−2.5, 2.5], y ∈ [1.2, 7.0] along the whole path.
fn fit_offset(kind: PathKind, offset: [f32; 2]) -> [f32; 2] {
    for k in (1..=10).rev() {
        let f = k as f32 / 10.0;
        let o = [offset[0] * f, offset[1] * f];
        let base = shift_for(o);
        let fits = (0..200).all(|i| {
            let t = i as f32 * 0.1;
            let (p, _) = path(kind, 1.0, 0.0, base).at(t);
            let q = [p[0] + o[0], p[1] + o[1]];
            [p, q]
                .iter()
                .all(|p| p[0].abs() <= 2.5 && (1.2..=7.0).contains(&p[1]))
        });
        if fits {
            return o;
        }
    }
    [0.0, 0.0]
}

fn multi(k: usize) -> Scenario {
    let paths = PathKind::ALL;
    let pick = |i: usize| paths[(k + i * 2) % paths.len()];
    let phase = |i: usize| ((k * 4 + i) as f32 * 0.23).fract();
    let objects = vec![
        ObjectSpec {
            kind: ObjectKind::Walker(k % 3),
            path: path(pick(0), 1.4, phase(0), [0.0, 0.0]),
            above_walker: None,
        },
        ObjectSpec {
            kind: ObjectKind::Walker((k + 1) % 3),
            path: path(pick(1), 1.6, phase(1), [0.0, 0.0]),
            above_walker: None,
        },
        ObjectSpec {
            kind: ObjectKind::Drone(k % 3, 1.5 + 0.1 * k as f32),
            path: path(pick(2), 2.0, phase(2), [0.0, 0.0]),
            above_walker: None,
        },
        ObjectSpec {
            kind: ObjectKind::Drone((k + 2) % 3, 2.6 - 0.1 * k as f32),
            path: path(pick(3), 1.6, phase(3), [0.0, 0.0]),
            above_walker: None,
        },
    ];
    Scenario {
        index: N_PAPER + k,
        name: format!("multi-{k:02}"),
        scene: SceneType::Multi,
        objects,
    }
}

/// Scenario by index: 0–209 the paper's set, 210–219 the multi-object scenes.
pub fn by_index(index: usize) -> Option<Scenario> {
    match index {
        i if i < N_PAPER => Some(paper(i)),
        i if i < N_PAPER + N_MULTI => Some(multi(i - N_PAPER)),
        _ => None,
    }
}

pub fn all() -> impl Iterator<Item = Scenario> {
    (0..N_PAPER + N_MULTI).filter_map(by_index)
}

/// Scenario by name or by index (as text).
pub fn find(name_or_index: &str) -> Result<Scenario, String> {
    if let Ok(i) = name_or_index.parse::<usize>() {
        return by_index(i)
            .ok_or_else(|| format!("scenario index {i} out of range 0..{}", N_PAPER + N_MULTI));
    }
    all().find(|s| s.name == name_or_index).ok_or_else(|| {
        let close: Vec<String> = all()
            .map(|s| s.name)
            .filter(|n| n.split('-').next() == name_or_index.split('-').next())
            .take(5)
            .collect();
        format!(
            "unknown scenario `{name_or_index}`; names look like `above-p2-circle-slow` (types human, drone, front, behind, left, right, above; multi-00..09){}",
            if close.is_empty() { String::new() } else { format!(", e.g. {}", close.join(", ")) }
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn there_are_210_paper_scenarios_with_unique_names_30_per_type() {
        let names: std::collections::BTreeSet<String> =
            (0..N_PAPER).map(|i| paper(i).name).collect();
        assert_eq!(names.len(), 210);
        for t in SceneType::PAPER {
            assert_eq!(
                (0..N_PAPER).filter(|&i| paper(i).scene == t).count(),
                30,
                "{t:?}"
            );
        }
        assert_eq!(paper(0).name, "human-w1-straight-x-slow");
        assert_eq!(
            find("above-p2-circle-slow").unwrap().scene,
            SceneType::Above
        );
        assert_eq!(find("215").unwrap().name, "multi-05");
        assert!(
            find("abov-p2")
                .unwrap_err()
                .contains("unknown scenario `abov-p2`")
        );
        assert!(find("999").unwrap_err().contains("out of range"));
    }

    #[test]
    fn pairs_keep_their_spacing_and_both_objects_stay_in_the_area() {
        for s in (0..N_PAPER).map(paper).filter(|s| s.objects.len() == 2) {
            let (a, b) = (&s.objects[0].path, &s.objects[1].path);
            for i in 0..100 {
                let t = i as f32 * 0.2;
                let (p, _) = a.at(t);
                let (q, _) = b.at(t);
                for r in [p, q] {
                    assert!(
                        r[0].abs() <= 2.5 && (1.2..=7.0).contains(&r[1]),
                        "{}: {r:?}",
                        s.name
                    );
                }
                let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
                match s.scene {
                    SceneType::Above => assert!(d < 1e-4, "{}", s.name),
                    _ => assert!(d > 0.4 && d <= 3.01, "{}: {d}", s.name),
                }
            }
        }
    }
}
