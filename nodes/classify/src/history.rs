//! Per-object feature histories for sequence models (the LSTM): the last `T` feature
//! vectors of each object seen, oldest first.
//!
//! Clusters carry no identity across frames, so objects are followed by their centroid:
//!
//! - Each frame, every (cluster, object) pair whose centroids are within `match_distance`
//!   in (x, y) is a candidate; pairs are taken nearest first, each cluster and each
//!   object at most once (greedy global nearest neighbour).
//! - A matched object appends the cluster's vector (dropping the oldest beyond `T`) and
//!   moves to the cluster's centroid.
//! - An unmatched cluster starts a new object. Until it has `T` vectors, its window is
//!   padded at the front by repeating its first vector (so a new object's first window is
//!   its first vector `T` times).
//! - An object unmatched for `forget_frames` frames in a row is dropped; a frame without
//!   clusters counts as a frame in which every object went unmatched.

use runtime_sdk::schemas::{ClusterFeature, FeatureSet, N_FEATURES};
use std::collections::VecDeque;

#[derive(Clone, Debug)]
struct Object {
    id: u64,
    xy: [f32; 2],
    history: VecDeque<[f32; N_FEATURES]>,
    /// Frames in a row without a match.
    unseen: u32,
}

#[derive(Clone, Debug)]
pub struct Histories {
    length: usize,
    match_distance: f32,
    forget_frames: u32,
    objects: Vec<Object>,
    next_id: u64,
    /// Reused between frames: candidate pairs (squared distance, cluster, object).
    pairs: Vec<(f32, usize, usize)>,
}

impl Histories {
    /// `length` = T (>= 1), `match_distance` in metres (> 0), `forget_frames` >= 1.
    pub fn new(length: usize, match_distance: f32, forget_frames: u32) -> Histories {
        Histories {
            length: length.max(1),
            match_distance,
            forget_frames: forget_frames.max(1),
            objects: Vec::new(),
            next_id: 0,
            pairs: Vec::new(),
        }
    }

    pub fn sequence_length(&self) -> usize {
        self.length
    }

    /// Objects currently followed.
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// One frame: match `clusters` to the objects, update the histories, age and drop the
    /// unmatched objects. Returns, per cluster, the index of its object (for
    /// [`window`](Self::window) and [`object_id`](Self::object_id)) until the next update.
    pub fn update(&mut self, clusters: &[ClusterFeature]) -> Vec<usize> {
        self.update_set(clusters, FeatureSet::Paper)
    }

    /// [`update`](Self::update) for features of `set` (which says where the x-y
    /// position of a cluster is: see `ClusterFeature::placement`).
    pub fn update_set(&mut self, clusters: &[ClusterFeature], set: FeatureSet) -> Vec<usize> {
        let xy_of = |c: &ClusterFeature| {
            let ([x, y, _], _) = c.placement(set);
            [x, y]
        };
        let max_d2 = self.match_distance * self.match_distance;
        self.pairs.clear();
        for (c, cluster) in clusters.iter().enumerate() {
            let [x, y] = xy_of(cluster);
            for (o, object) in self.objects.iter().enumerate() {
                let d2 = (x - object.xy[0]).powi(2) + (y - object.xy[1]).powi(2);
                // NaN distances never match.
                if d2 <= max_d2 {
                    self.pairs.push((d2, c, o));
                }
            }
        }
        // Nearest first; ties in cluster then object order, so results are deterministic.
        self.pairs
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut cluster_object: Vec<Option<usize>> = vec![None; clusters.len()];
        let mut object_matched = vec![false; self.objects.len()];
        for &(_, c, o) in &self.pairs {
            if cluster_object[c].is_none() && !object_matched[o] {
                cluster_object[c] = Some(o);
                object_matched[o] = true;
            }
        }
        for (c, o) in cluster_object.iter().enumerate() {
            if let Some(o) = *o {
                let object = &mut self.objects[o];
                object.history.push_back(clusters[c].values);
                while object.history.len() > self.length {
                    object.history.pop_front();
                }
                object.xy = xy_of(&clusters[c]);
                object.unseen = 0;
            }
        }
        // Age the unmatched, drop the forgotten, and remap the indices of the survivors.
        let mut new_index = vec![usize::MAX; self.objects.len()];
        let mut kept = 0;
        for (o, object) in self.objects.iter_mut().enumerate() {
            if !object_matched[o] {
                object.unseen += 1;
            }
            if object.unseen < self.forget_frames {
                new_index[o] = kept;
                kept += 1;
            }
        }
        let forget = self.forget_frames;
        self.objects.retain(|o| o.unseen < forget);
        let mut result = Vec::with_capacity(clusters.len());
        for (c, o) in cluster_object.into_iter().enumerate() {
            match o {
                Some(o) => result.push(new_index[o]),
                None => {
                    let values = clusters[c].values;
                    self.objects.push(Object {
                        id: self.next_id,
                        xy: xy_of(&clusters[c]),
                        history: VecDeque::from([values]),
                        unseen: 0,
                    });
                    self.next_id += 1;
                    result.push(self.objects.len() - 1);
                }
            }
        }
        result
    }

    /// Append object `index`'s window to `out`: `T` vectors, oldest first, padded at the
    /// front with its first vector.
    pub fn window(&self, index: usize, out: &mut Vec<f32>) {
        let history = &self.objects[index].history;
        let first = history.front().copied().unwrap_or([0.0; N_FEATURES]);
        for _ in history.len()..self.length {
            out.extend_from_slice(&first);
        }
        for v in history {
            out.extend_from_slice(v);
        }
    }

    /// A stable id of object `index` (ids are never reused).
    pub fn object_id(&self, index: usize) -> u64 {
        self.objects[index].id
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cluster at (x, y) whose other values are all `tag`.
    fn cluster(x: f32, y: f32, tag: f32) -> ClusterFeature {
        let mut values = [tag; N_FEATURES];
        values[0] = x;
        values[1] = y;
        ClusterFeature {
            cluster_id: 0,
            values,
            ..Default::default()
        }
    }

    fn tags(h: &Histories, index: usize) -> Vec<f32> {
        let mut out = Vec::new();
        h.window(index, &mut out);
        out.chunks(N_FEATURES).map(|v| v[2]).collect()
    }

    /// The cluster at `index` continues object `id`, whose window now holds `expected`.
    #[track_caller]
    fn assert_continues(h: &Histories, index: usize, id: u64, expected: &[f32]) {
        assert_eq!(h.object_id(index), id);
        assert_eq!(tags(h, index), expected);
    }

    #[test]
    fn a_new_object_is_padded_with_its_first_vector() {
        let mut h = Histories::new(3, 0.5, 5);
        let idx = h.update(&[cluster(1.0, 2.0, 7.0)]);
        assert_eq!(idx, vec![0]);
        let mut out = Vec::new();
        h.window(0, &mut out);
        assert_eq!(out.len(), 3 * N_FEATURES);
        assert_eq!(tags(&h, 0), vec![7.0, 7.0, 7.0]);
        let idx = h.update(&[cluster(1.1, 2.0, 8.0)]);
        assert_eq!(tags(&h, idx[0]), vec![7.0, 7.0, 8.0]);
    }

    #[test]
    fn the_window_keeps_the_last_t_vectors_oldest_first() {
        let mut h = Histories::new(3, 0.5, 5);
        let mut idx = Vec::new();
        for (i, x) in [0.0f32, 0.1, 0.2, 0.3, 0.4].iter().enumerate() {
            idx = h.update(&[cluster(*x, 0.0, i as f32)]);
        }
        assert_eq!(h.len(), 1);
        assert_eq!(tags(&h, idx[0]), vec![2.0, 3.0, 4.0]);
    }

    #[test]
    fn clusters_follow_their_nearest_object_whatever_their_order() {
        let mut h = Histories::new(2, 0.5, 5);
        let first = h.update(&[cluster(0.0, 0.0, 1.0), cluster(3.0, 0.0, 2.0)]);
        let (a, b) = (h.object_id(first[0]), h.object_id(first[1]));
        // Next frame: listed the other way round, both moved a little.
        let second = h.update(&[cluster(3.2, 0.1, 20.0), cluster(0.2, -0.1, 10.0)]);
        assert_continues(&h, second[0], b, &[2.0, 20.0]);
        assert_continues(&h, second[1], a, &[1.0, 10.0]);
    }

    #[test]
    fn beyond_match_distance_is_a_new_object() {
        let mut h = Histories::new(2, 0.5, 5);
        let first = h.update(&[cluster(0.0, 0.0, 1.0)]);
        let second = h.update(&[cluster(0.6, 0.0, 2.0)]);
        assert_ne!(h.object_id(first[0]), h.object_id(second[0]));
        assert_eq!(tags(&h, second[0]), vec![2.0, 2.0]);
        assert_eq!(h.len(), 2, "the old object is kept until forgotten");
        // Only (x, y) counts: far apart in z is still the same object.
        let mut h = Histories::new(2, 0.5, 5);
        let first = h.update(&[cluster(0.0, 0.0, 1.0)]);
        let mut high = cluster(0.1, 0.0, 1.0);
        high.values[2] = 9.0;
        let second = h.update(&[high]);
        assert_eq!(h.object_id(first[0]), h.object_id(second[0]));
    }

    #[test]
    fn two_clusters_near_one_object_the_nearest_takes_it() {
        let mut h = Histories::new(2, 0.5, 5);
        let first = h.update(&[cluster(0.0, 0.0, 1.0)]);
        let id = h.object_id(first[0]);
        let second = h.update(&[cluster(0.4, 0.0, 2.0), cluster(0.1, 0.0, 3.0)]);
        assert_continues(&h, second[1], id, &[1.0, 3.0]);
        assert_ne!(h.object_id(second[0]), id);
        assert_eq!(tags(&h, second[0]), vec![2.0, 2.0]);
    }

    #[test]
    fn objects_unseen_for_forget_frames_are_dropped() {
        let mut h = Histories::new(2, 0.5, 3);
        let first = h.update(&[cluster(0.0, 0.0, 1.0)]);
        let id = h.object_id(first[0]);
        h.update(&[]);
        h.update(&[]);
        assert_eq!(h.len(), 1, "unseen for 2 frames: kept");
        // Back after 2 missed frames: same object, history intact.
        let back = h.update(&[cluster(0.1, 0.0, 2.0)]);
        assert_continues(&h, back[0], id, &[1.0, 2.0]);
        h.update(&[]);
        h.update(&[]);
        h.update(&[]);
        assert!(h.is_empty(), "unseen for 3 frames: dropped");
        let again = h.update(&[cluster(0.1, 0.0, 5.0)]);
        assert_ne!(h.object_id(again[0]), id);
        assert_eq!(tags(&h, again[0]), vec![5.0, 5.0]);
    }

    #[test]
    fn indices_stay_valid_when_objects_are_dropped_in_the_same_frame() {
        let mut h = Histories::new(2, 0.5, 1);
        h.update(&[
            cluster(0.0, 0.0, 1.0),
            cluster(5.0, 0.0, 2.0),
            cluster(9.0, 0.0, 3.0),
        ]);
        // Only the last object is matched; the first two are dropped (forget_frames 1).
        let idx = h.update(&[cluster(10.0, 10.0, 4.0), cluster(9.1, 0.0, 30.0)]);
        assert_eq!(h.len(), 2);
        assert_eq!(tags(&h, idx[1]), vec![3.0, 30.0]);
        assert_eq!(tags(&h, idx[0]), vec![4.0, 4.0]);
    }

    #[test]
    fn nan_centroids_never_match() {
        let mut h = Histories::new(2, 0.5, 5);
        h.update(&[cluster(f32::NAN, 0.0, 1.0)]);
        let idx = h.update(&[cluster(f32::NAN, 0.0, 2.0)]);
        assert_eq!(h.len(), 2);
        assert_eq!(tags(&h, idx[0]), vec![2.0, 2.0]);
    }
}
