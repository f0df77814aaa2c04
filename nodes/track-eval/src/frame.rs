//! One evaluated frame: the truth objects and the track hypotheses as plain points, and the
//! distances between them.

use runtime_sdk::schemas::{Class, GroundTruth, Tracks};

/// A truth object or a track, reduced to what the metrics use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Object {
    pub id: u32,
    pub position: [f64; 3],
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    pub truth: Vec<Object>,
    pub hyps: Vec<Object>,
}

impl Frame {
    /// Truth = every object of the frame, hypotheses = every track the tracker emitted
    /// (tentative and coasting ones included: whatever the tracker publishes is its claim).
    /// With `class`, only the truth objects of that class.
    pub fn from_messages(truth: &GroundTruth, tracks: &Tracks, class: Option<Class>) -> Frame {
        let widen = |p: [f32; 3]| p.map(f64::from);
        Frame {
            truth: truth
                .objects
                .iter()
                .filter(|o| class.is_none_or(|c| o.class == c))
                .map(|o| Object {
                    id: o.id,
                    position: widen(o.position),
                })
                .collect(),
            hyps: tracks
                .tracks
                .iter()
                .map(|t| Object {
                    id: t.id,
                    position: widen(t.position),
                })
                .collect(),
        }
    }

    /// The first id that occurs twice among the truth objects or among the tracks, if any.
    /// Identity metrics are meaningless for such a frame.
    pub fn duplicate_id(&self) -> Option<(&'static str, u32)> {
        for (what, list) in [("truth", &self.truth), ("track", &self.hyps)] {
            let mut ids: Vec<u32> = list.iter().map(|o| o.id).collect();
            ids.sort_unstable();
            if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
                return Some((what, w[0]));
            }
        }
        None
    }

    /// Euclidean distances over the first `dims` coordinates (2 = ground plane x, y;
    /// 3 = x, y, z). A non-finite coordinate gives an infinite distance, so such an object
    /// never matches anything.
    pub fn distances(&self, dims: usize) -> Distances {
        let mut data = Vec::with_capacity(self.truth.len() * self.hyps.len());
        for t in &self.truth {
            for h in &self.hyps {
                let d = (0..dims)
                    .map(|k| (t.position[k] - h.position[k]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                data.push(if d.is_finite() { d } else { f64::INFINITY });
            }
        }
        Distances {
            rows: self.truth.len(),
            cols: self.hyps.len(),
            data,
        }
    }
}

/// Row = truth object, column = hypothesis, in the order of [`Frame`].
#[derive(Clone, Debug, PartialEq)]
pub struct Distances {
    pub rows: usize,
    pub cols: usize,
    data: Vec<f64>,
}

impl Distances {
    pub fn get(&self, row: usize, col: usize) -> f64 {
        self.data[row * self.cols + col]
    }
}

/// Test helper: a frame from `(id, x, y)` truth objects and tracks (z = 0).
#[cfg(test)]
pub(crate) fn frame_xy(truth: &[(u32, f64, f64)], hyps: &[(u32, f64, f64)]) -> Frame {
    let objects = |list: &[(u32, f64, f64)]| {
        list.iter()
            .map(|&(id, x, y)| Object {
                id,
                position: [x, y, 0.0],
            })
            .collect()
    };
    Frame {
        truth: objects(truth),
        hyps: objects(hyps),
    }
}

/// Test helper: feeds `frames` to the per-sequence scorer `s` with 2-D distances, through
/// its `frame` method; returns it for its counts.
#[cfg(test)]
pub(crate) fn score_2d<S, R>(
    mut s: S,
    frames: &[Frame],
    frame: impl Fn(&mut S, &Frame, &Distances) -> R,
) -> S {
    for f in frames {
        frame(&mut s, f, &f.distances(2));
    }
    s
}

/// One object (id 1) walking along x, one track (id 9) exactly on it, 5 frames.
#[cfg(test)]
pub(crate) fn perfect_track_frames() -> Vec<Frame> {
    (0..5)
        .map(|k| frame_xy(&[(1, k as f64, 0.0)], &[(9, k as f64, 0.0)]))
        .collect()
}

/// Two objects, ten frames: A (id 1) at (0, 0), B (id 2) at (10, 0); B followed by
/// track 20 throughout, A by track 10 in frames 0–3 and track 30 in 4–9, all 0.1 m off
/// in x (one id switch).
#[cfg(test)]
pub(crate) fn one_id_switch_frames() -> Vec<Frame> {
    (0..10)
        .map(|k| {
            let a_track = if k < 4 { 10 } else { 30 };
            frame_xy(
                &[(1, 0.0, 0.0), (2, 10.0, 0.0)],
                &[(a_track, 0.1, 0.0), (20, 10.1, 0.0)],
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obj(id: u32, x: f64, y: f64, z: f64) -> Object {
        Object {
            id,
            position: [x, y, z],
        }
    }

    #[test]
    fn distances_in_2d_and_3d_and_non_finite() {
        let f = Frame {
            truth: vec![obj(1, 0.0, 0.0, 0.0)],
            hyps: vec![obj(5, 3.0, 4.0, 12.0), obj(6, f64::NAN, 0.0, 0.0)],
        };
        let d2 = f.distances(2);
        assert_eq!((d2.rows, d2.cols, d2.get(0, 0)), (1, 2, 5.0));
        assert_eq!(f.distances(3).get(0, 0), 13.0);
        assert_eq!(d2.get(0, 1), f64::INFINITY);
    }

    #[test]
    fn finds_duplicate_ids() {
        let mut f = Frame {
            truth: vec![obj(1, 0.0, 0.0, 0.0), obj(2, 0.0, 0.0, 0.0)],
            hyps: vec![obj(1, 0.0, 0.0, 0.0)],
        };
        assert_eq!(f.duplicate_id(), None);
        f.hyps.push(obj(1, 1.0, 0.0, 0.0));
        assert_eq!(f.duplicate_id(), Some(("track", 1)));
    }
}
