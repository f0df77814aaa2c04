//! The multi-object tracker: one `step` per frame of detections.
//!
//! Per frame: compute dt; drop unusable detections; predict every track; associate in two
//! rounds (confirmed and coasting tracks first, then tentative tracks with what is left,
//! so a burst of false tracks cannot take a real object's detection); update, count hits
//! and misses; start tentative tracks from the detections nobody took; advance the
//! lifecycle; delete. See README.md for the rules.

use crate::association::{Costs, assign, greedy};
use crate::class_vote::ClassVote;
use crate::config::{Emit, Model, TrackerConfig};
use crate::motion::Motion;
use runtime_sdk::NodeError;
use runtime_sdk::schemas::{Class, Detection, Detections, Track, TrackState, Tracks};

/// One live track with what the lifecycle needs.
#[derive(Clone, Debug)]
struct LiveTrack {
    id: u32,
    motion: Motion,
    vote: ClassVote,
    state: TrackState,
    /// Frames since birth (0 in the birth frame).
    age: u32,
    /// Frames with a detection, the birth frame included.
    hits: u32,
    /// Consecutive frames without a detection.
    misses: u32,
    /// Seconds since its last detection (the sum of those frames' dt).
    coast_s: f64,
    /// Seconds of evidence: the sum of dt over the frames with a detection (`coast_ratio`).
    seen_s: f64,
    /// Bit k set = a detection k frames ago (bit 0 = this frame).
    history: u64,
    /// Frames in a row this track has duplicated another (see `merge_duplicates`).
    duplicate_frames: u32,
    /// Where its last detection put it (x, y, z).
    last_seen: [f64; 3],
    /// Where its first detection put it, and whether one since was farther than
    /// `static_radius` from there (`static_confirm_s`).
    born_at: [f64; 3],
    moved: bool,
    /// Set by `advance` on the frame it leaves Tentative (for `recover_ids`).
    just_confirmed: bool,
}

/// A confirmed track that was deleted, kept `recover_time` seconds for `recover_ids`.
#[derive(Clone, Debug)]
struct Lost {
    id: u32,
    last_seen: [f64; 3],
    vote: ClassVote,
    at_s: f64,
}

pub struct Tracker {
    config: TrackerConfig,
    tracks: Vec<LiveTrack>,
    next_id: u32,
    /// Stamp of the previous frame, when it had one.
    last_stamp: Option<u64>,
    /// Seconds since the first frame (the sum of the frames' dt).
    clock_s: f64,
    lost: Vec<Lost>,
    /// This frame's Noise detections taken as an established track's (`take_noise`): the
    /// detection's index in the frame, and the track's class and class share.
    noise_taken: Vec<(usize, Class, f32)>,
}

fn pos64(d: &Detection) -> [f64; 3] {
    d.position.map(f64::from)
}

fn finite_score(d: &Detection) -> f64 {
    if d.score.is_finite() {
        f64::from(d.score)
    } else {
        0.0
    }
}

impl Tracker {
    pub fn new(config: TrackerConfig) -> Result<Tracker, NodeError> {
        config.check()?;
        Ok(Tracker {
            config,
            tracks: Vec::new(),
            next_id: 1,
            last_stamp: None,
            clock_s: 0.0,
            lost: Vec::new(),
            noise_taken: Vec::new(),
        })
    }

    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    /// One frame: the tracks to emit (per `emit`), by id.
    pub fn step(&mut self, frame: &Detections) -> Vec<Track> {
        let dt = self.dt(frame.header.stamp_ns);
        self.clock_s += dt;
        let moved: Vec<Detection> = frame.detections.iter().map(|d| self.centre_of(d)).collect();
        // Frame indices of the usable detections (`dets[j]` is `moved[usable[j]]`).
        let usable: Vec<usize> = (0..moved.len())
            .filter(|&k| self.usable(&moved[k]))
            .collect();
        let dets: Vec<&Detection> = usable.iter().map(|&k| &moved[k]).collect();
        for t in &mut self.tracks {
            t.motion.predict(dt, self.config.q);
            t.age = t.age.saturating_add(1);
            t.history <<= 1;
        }

        let costs = self.costs(&dets);
        let taken = self.associate(&costs);

        let mut det_used = vec![false; dets.len()];
        for (t, det) in self.tracks.iter_mut().zip(&taken) {
            match *det {
                Some(j) => {
                    det_used[j] = true;
                    hit(t, dets[j], &self.config);
                    t.seen_s += dt;
                }
                None => {
                    t.misses = t.misses.saturating_add(1);
                    t.coast_s += dt;
                }
            }
            advance(t, &self.config);
        }
        self.take_noise(&moved, &usable, &taken);

        for (j, d) in dets.iter().enumerate() {
            if det_used[j] {
                continue;
            }
            // A leftover close to a track that was just updated is most likely a piece
            // of the same object (radar clusters of walkers split), unless height or
            // class already said it is another object.
            let fragment = taken.iter().enumerate().any(|(i, det)| {
                det.is_some()
                    && costs.get(i, j).is_finite()
                    && self.distance(&self.tracks[i], d) < self.config.birth_distance
            });
            if !fragment {
                self.birth(d, dt);
            }
        }

        self.merge_duplicates();
        self.delete_dead();
        self.recover_ids();
        self.emitted()
    }

    /// Deletes the dead tracks; the established ones among them are remembered as lost.
    fn delete_dead(&mut self) {
        let (config, now) = (&self.config, self.clock_s);
        let lost = &mut self.lost;
        self.tracks.retain(|t| {
            let dead = dead(t, config);
            if dead && config.recover_time > 0.0 && t.state != TrackState::Tentative {
                lost.push(Lost {
                    id: t.id,
                    last_seen: t.last_seen,
                    vote: t.vote.clone(),
                    at_s: now,
                });
            }
            !dead
        });
        lost.retain(|l| now - l.at_s <= config.recover_time);
    }

    /// A track confirmed this frame near where a lost track was last seen, recently and
    /// without a class conflict, is that object again: it takes the lost track's id (the
    /// nearest such; each lost id once). Without this a person the radar misses for longer
    /// than `max_misses` frames comes back under a new id.
    fn recover_ids(&mut self) {
        let c = &self.config;
        // Rows: the tracks, only those confirmed this frame allowed; columns: the lost ids.
        let mut costs = Costs::new(self.tracks.len(), self.lost.len());
        for (i, t) in self.tracks.iter_mut().enumerate() {
            if !std::mem::take(&mut t.just_confirmed) || c.recover_time <= 0.0 {
                continue;
            }
            let p = t.motion.position();
            for (k, l) in self.lost.iter().enumerate() {
                let d = (l.last_seen[0] - p[0]).hypot(l.last_seen[1] - p[1]);
                if d <= c.recover_distance
                    && !opposite_classes(&l.vote, &t.vote, c.class_confidence)
                {
                    costs.set(i, k, d);
                }
            }
        }
        // Nearest pairs first (greedy), so two new tracks near one lost id give it to the
        // nearer; the distance limit is already in the costs.
        let mut recovered = vec![false; self.lost.len()];
        for (i, k) in greedy(&costs, f64::INFINITY) {
            self.tracks[i].id = self.lost[k].id;
            recovered[k] = true;
        }
        let mut done = recovered.into_iter();
        self.lost.retain(|_| !done.next().unwrap_or(false));
    }

    /// `step` with the input's header: one `Tracks` per `Detections`.
    pub fn frame(&mut self, frame: &Detections) -> Tracks {
        Tracks {
            header: frame.header.clone(),
            tracks: self.step(frame),
        }
    }

    /// The frame's detections as the tracker saw them: each Noise detection taken by a
    /// track (`take_noise`) carries that track's class, and its class share as the score;
    /// the others are as they came. Call after `step`/`frame` on the same frame.
    pub fn labelled(&self, frame: &Detections) -> Detections {
        let mut out = frame.clone();
        for &(k, class, share) in &self.noise_taken {
            if let Some(d) = out.detections.get_mut(k) {
                d.class = class;
                d.score = share;
            }
        }
        out
    }

    /// `take_noise`: an established Human or Drone track that no detection reached this
    /// frame takes the nearest Noise detection inside its gate, `max_dz` and
    /// `birth_distance`, nearest pairs first. On a real radar the classifier calls the
    /// person's own cluster Noise in single frames (MARS subject 1: 150 of 2,362 frames);
    /// the track says where the person is. Only the label changes: the track is not
    /// updated, so clutter never keeps a track alive (it is gone `max_coast_s` after its
    /// last real detection), and updating it made subject 1's MOTA worse (0.962 → 0.912).
    /// `usable` and `taken` are the association's: a Noise detection a track already took
    /// (with `drop_noise` off) is not taken again.
    fn take_noise(&mut self, frame: &[Detection], usable: &[usize], taken: &[Option<usize>]) {
        self.noise_taken.clear();
        let c = &self.config;
        if !c.take_noise {
            return;
        }
        let paired: Vec<usize> = taken.iter().flatten().map(|&j| usable[j]).collect();
        let noise: Vec<usize> = (0..frame.len())
            .filter(|&k| {
                frame[k].class == Class::Noise && self.placed(&frame[k]) && !paired.contains(&k)
            })
            .collect();
        let candidates: Vec<&Detection> = noise.iter().map(|&k| &frame[k]).collect();
        // The association's own costs (height gate, Mahalanobis distance; `greedy` applies
        // the gate), kept for the tracks that may take one and within `birth_distance`: the
        // gate of a coasting track grows with q, and `birth_distance` is where the tracker
        // already takes a leftover for a piece of the track's object.
        let mut costs = self.costs(&candidates);
        for (i, t) in self.tracks.iter().enumerate() {
            let may_take = taken[i].is_none()
                && t.state != TrackState::Tentative
                && matches!(t.vote.class(), Class::Human | Class::Drone);
            for (col, d) in candidates.iter().enumerate() {
                if !may_take || self.distance(t, d) >= c.birth_distance {
                    costs.set(i, col, f64::INFINITY);
                }
            }
        }
        for (i, col) in greedy(&costs, c.gate) {
            let t = &self.tracks[i];
            self.noise_taken
                .push((noise[col], t.vote.class(), t.vote.confidence() as f32));
        }
    }

    /// Every live track, tentative ones included, by id.
    pub fn live_tracks(&self) -> Vec<Track> {
        self.tracks.iter().map(|t| self.output(t)).collect()
    }

    /// The tracks `emit` selects, by id.
    pub fn emitted(&self) -> Vec<Track> {
        let all = self.config.emit == Emit::All;
        self.tracks
            .iter()
            .filter(|t| all || t.state != TrackState::Tentative)
            .map(|t| self.output(t))
            .collect()
    }

    /// The id the next new track gets.
    pub fn next_id(&self) -> u32 {
        self.next_id
    }

    fn dt(&mut self, stamp: u64) -> f64 {
        let dt = match self.last_stamp {
            Some(prev) if stamp > prev => (stamp - prev) as f64 * 1e-9,
            _ => self.config.dt,
        };
        // 0 = no stamp: the next frame falls back to config.dt as well.
        self.last_stamp = (stamp > 0).then_some(stamp);
        dt
    }

    /// The detection with its position moved by `radial_offset` along the sensor ray.
    fn centre_of(&self, d: &Detection) -> Detection {
        let mut d = d.clone();
        self.config.radial_offset.apply(&mut d);
        d
    }

    fn usable(&self, d: &Detection) -> bool {
        let c = &self.config;
        self.placed(d)
            && !(c.drop_noise && d.class == Class::Noise)
            && (c.classes.is_empty() || c.classes.contains(&d.class))
            && finite_score(d) >= c.min_score
    }

    /// A finite position inside the area.
    fn placed(&self, d: &Detection) -> bool {
        let [x, y, z] = pos64(d);
        x.is_finite() && y.is_finite() && z.is_finite() && self.config.in_area(x, y)
    }

    /// Tracks × detections; ∞ where height or class forbids the pair.
    fn costs(&self, dets: &[&Detection]) -> Costs {
        let c = &self.config;
        let mut costs = Costs::new(self.tracks.len(), dets.len());
        for (i, t) in self.tracks.iter().enumerate() {
            let z = t.motion.position()[2];
            for (j, d) in dets.iter().enumerate() {
                let pos = pos64(d);
                if c.max_dz.is_some_and(|max| (pos[2] - z).abs() > max) {
                    continue;
                }
                if c.class_gate
                    && t.state != TrackState::Tentative
                    && class_conflict(&t.vote, d, c.class_confidence)
                {
                    continue;
                }
                if let Some(d2) = t.motion.mahalanobis2(pos, c.sigma) {
                    costs.set(i, j, d2);
                }
            }
        }
        costs
    }

    /// Detection index per track: established tracks choose first, tentative ones take
    /// from the rest.
    fn associate(&self, costs: &Costs) -> Vec<Option<usize>> {
        let mut taken: Vec<Option<usize>> = vec![None; self.tracks.len()];
        let mut det_free = vec![true; costs.cols];
        for tentative in [false, true] {
            let rows: Vec<usize> = (0..self.tracks.len())
                .filter(|&i| (self.tracks[i].state == TrackState::Tentative) == tentative)
                .collect();
            let cols: Vec<usize> = (0..costs.cols).filter(|&j| det_free[j]).collect();
            let mut sub = Costs::new(rows.len(), cols.len());
            for (r, &i) in rows.iter().enumerate() {
                for (c, &j) in cols.iter().enumerate() {
                    sub.set(r, c, costs.get(i, j));
                }
            }
            for (r, c) in assign(self.config.association, &sub, self.config.gate) {
                taken[rows[r]] = Some(cols[c]);
                det_free[cols[c]] = false;
            }
        }
        taken
    }

    /// Track (as updated) to detection: x-y, or x-y-z in cv3d.
    fn distance(&self, t: &LiveTrack, d: &Detection) -> f64 {
        let (p, q) = (t.motion.position(), pos64(d));
        let dims = if self.config.model == Model::Cv3d {
            3
        } else {
            2
        };
        (0..dims).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt()
    }

    /// Two established tracks that stay on one object (close in x-y, within `max_dz`,
    /// moving alike, no class conflict) for `merge_frames` frames: the one with fewer hits
    /// (the younger on a tie) is deleted, so one object keeps one id.
    fn merge_duplicates(&mut self) {
        let c = &self.config;
        if c.merge_distance <= 0.0 {
            return;
        }
        let n = self.tracks.len();
        let mut duplicate = vec![false; n];
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (&self.tracks[i], &self.tracks[j]);
                if a.state == TrackState::Tentative || b.state == TrackState::Tentative {
                    continue;
                }
                let (pa, pb) = (a.motion.position(), b.motion.position());
                let (va, vb) = (a.motion.velocity(), b.motion.velocity());
                let close = (pa[0] - pb[0]).hypot(pa[1] - pb[1]) < c.merge_distance
                    && c.max_dz.is_none_or(|max| (pa[2] - pb[2]).abs() <= max)
                    && (va[0] - vb[0]).hypot(va[1] - vb[1]) < c.merge_speed
                    && !opposite_classes(&a.vote, &b.vote, c.class_confidence);
                if close {
                    // The weaker one is the duplicate; on equal hits the younger (larger id).
                    let weaker = if (a.hits, b.id) >= (b.hits, a.id) {
                        j
                    } else {
                        i
                    };
                    duplicate[weaker] = true;
                }
            }
        }
        for (t, dup) in self.tracks.iter_mut().zip(duplicate) {
            t.duplicate_frames = if dup { t.duplicate_frames + 1 } else { 0 };
        }
        let frames = c.merge_frames;
        self.tracks.retain(|t| t.duplicate_frames < frames);
    }

    fn birth(&mut self, d: &Detection, dt: f64) {
        let c = &self.config;
        let mut t = LiveTrack {
            id: self.next_id,
            motion: Motion::new(c.model, pos64(d), c.sigma, c.init_velocity_std),
            vote: ClassVote::default(),
            state: TrackState::Tentative,
            age: 0,
            hits: 1,
            misses: 0,
            coast_s: 0.0,
            seen_s: dt,
            history: 1,
            duplicate_frames: 0,
            last_seen: pos64(d),
            born_at: pos64(d),
            moved: false,
            just_confirmed: false,
        };
        t.vote
            .add(d.class, d.score, c.class_decay, c.class_hysteresis);
        advance(&mut t, c);
        // Ids are never given to another object (`recover_ids` gives a lost id back to
        // the same one); 4·10⁹ tracks are out of reach of any recording.
        self.next_id = self.next_id.saturating_add(1);
        self.tracks.push(t);
    }

    fn output(&self, t: &LiveTrack) -> Track {
        let c = &self.config;
        Track {
            id: t.id,
            class: t.vote.class(),
            state: t.state,
            position: t.motion.position().map(|v| v as f32),
            velocity: t.motion.velocity().map(|v| v as f32),
            position_std: t.motion.position_std(c.sigma, c.z_alpha).map(|v| v as f32),
            age: t.age,
            hits: t.hits,
        }
    }
}

/// A confident Human track must not take a confident Drone detection, nor the reverse:
/// a drone hovering over a walker's head is inside the walker's x-y gate. Applied to
/// confirmed and coasting tracks only: a tentative track's class rests on one or two
/// detections, and gating on it would split one object into several tentative tracks.
fn class_conflict(vote: &ClassVote, d: &Detection, confidence: f64) -> bool {
    let opposite = matches!(
        (vote.class(), d.class),
        (Class::Human, Class::Drone) | (Class::Drone, Class::Human)
    );
    opposite && finite_score(d) >= confidence && vote.confidence() >= confidence
}

/// Both tracks confidently of opposite classes (a drone over a walker's head).
fn opposite_classes(a: &ClassVote, b: &ClassVote, confidence: f64) -> bool {
    let opposite = matches!(
        (a.class(), b.class()),
        (Class::Human, Class::Drone) | (Class::Drone, Class::Human)
    );
    opposite && a.confidence() >= confidence && b.confidence() >= confidence
}

fn hit(t: &mut LiveTrack, d: &Detection, c: &TrackerConfig) {
    t.motion.update(pos64(d), c.sigma, c.z_alpha);
    t.vote
        .add(d.class, d.score, c.class_decay, c.class_hysteresis);
    t.hits = t.hits.saturating_add(1);
    t.misses = 0;
    t.coast_s = 0.0;
    t.history |= 1;
    t.last_seen = pos64(d);
    let [x, y, _] = t.last_seen;
    t.moved |= (x - t.born_at[0]).hypot(y - t.born_at[1]) > c.static_radius;
}

/// State transitions after this frame's hit or miss.
fn advance(t: &mut LiveTrack, c: &TrackerConfig) {
    let hit = t.history & 1 == 1;
    let was_tentative = t.state == TrackState::Tentative;
    t.state = match t.state {
        TrackState::Tentative if recent_hits(t, c) >= c.confirm_hits && enough_standing(t, c) => {
            TrackState::Confirmed
        }
        TrackState::Tentative => TrackState::Tentative,
        TrackState::Confirmed | TrackState::Coasting if hit => TrackState::Confirmed,
        TrackState::Confirmed | TrackState::Coasting => TrackState::Coasting,
    };
    t.just_confirmed = was_tentative && t.state == TrackState::Confirmed;
}

/// `static_confirm_s`: a track that has not moved needs that much evidence.
fn enough_standing(t: &LiveTrack, c: &TrackerConfig) -> bool {
    t.moved || c.static_confirm_s.is_none_or(|s| t.seen_s >= s - 1e-6)
}

/// Hits in the last `confirm_window` frames.
fn recent_hits(t: &LiveTrack, c: &TrackerConfig) -> u32 {
    let mask = if c.confirm_window >= 64 {
        u64::MAX
    } else {
        (1u64 << c.confirm_window) - 1
    };
    (t.history & mask).count_ones()
}

fn dead(t: &LiveTrack, c: &TrackerConfig) -> bool {
    let [x, y, z] = t.motion.position();
    if !(x.is_finite() && y.is_finite() && z.is_finite() && c.in_area(x, y)) {
        return true;
    }
    match t.state {
        // Its first N frames (ages 0..N) are all a tentative track gets to collect M hits.
        TrackState::Tentative => {
            let left = c.confirm_window.saturating_sub(t.age.saturating_add(1));
            t.hits.saturating_add(left) < c.confirm_hits
        }
        // The 1 µs slack: dt sums of a steady frame rate must reach a whole-frame limit.
        TrackState::Confirmed | TrackState::Coasting => {
            let out_of_evidence = c
                .coast_ratio
                .is_some_and(|r| t.misses > 0 && t.coast_s >= r * t.seen_s - 1e-6);
            out_of_evidence
                || match c.max_coast_s {
                    Some(limit) => t.coast_s >= limit - 1e-6,
                    None => t.misses >= c.max_misses,
                }
        }
    }
}
