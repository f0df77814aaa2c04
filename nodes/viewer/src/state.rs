//! What the page draws: the latest Tracks (with short trails), cloud and detections, turned
//! into one JSON snapshot. Pure data, no I/O, so the rules are testable without a server.

pub use runtime_sdk::names::class_name;
use runtime_sdk::names::state_name;
use runtime_sdk::schemas::{Detections, PointCloud, Tracks};
use serde::Serialize;
use std::collections::{HashMap, VecDeque};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Arrivals older than this do not count towards the receive rate, so it falls to 0 when
/// the stream stalls instead of freezing at its last value.
const RATE_WINDOW: Duration = Duration::from_secs(2);
/// At most this many arrivals are kept for the rate (enough for a steady estimate).
const RATE_SAMPLES: usize = 32;

/// Wall-clock milliseconds since the Unix epoch; the page compares it with `Date.now()`.
pub fn wall_ms() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs_f64() * 1e3)
        .unwrap_or(0.0)
}

/// Rounds to centimetres: keeps the JSON short (positions are metres).
fn cm(v: f32) -> f64 {
    (v as f64 * 100.0).round() / 100.0
}

#[derive(Serialize, Debug, Clone)]
pub struct TrackView {
    pub id: u32,
    pub class: &'static str,
    pub state: &'static str,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub vx: f64,
    pub vy: f64,
    /// 1σ position uncertainty in x and y, metres.
    pub std: [f64; 2],
    pub age: u32,
    pub hits: u32,
    /// Oldest first, the current position last.
    pub trail: Vec<[f64; 2]>,
}

#[derive(Serialize, Debug, Clone)]
pub struct DetectionView {
    pub x: f64,
    pub y: f64,
    pub class: &'static str,
    pub score: f64,
}

/// The figures of the stats line.
#[derive(Serialize, Debug, Clone, Default)]
pub struct Stats {
    /// Tracks messages per wall-clock second, as received by the node.
    pub fps: f64,
    /// Tracks messages received so far.
    pub frames: u64,
    pub n_tracks: usize,
    pub n_points: usize,
    pub n_detections: usize,
    /// Open `/events` streams.
    pub clients: usize,
}

/// One snapshot: the body of `/state` and of every `frame` event.
#[derive(Serialize, Debug, Clone)]
pub struct Snapshot {
    pub seq: u64,
    pub stamp_ns: u64,
    pub frame_id: String,
    /// Wall clock when the node received the latest Tracks (0 before the first).
    pub arrival_ms: f64,
    /// Wall clock when this snapshot was made (pushed, for events).
    pub sent_ms: f64,
    pub ended: bool,
    pub area: [f32; 4],
    pub stats: Stats,
    pub tracks: Vec<TrackView>,
    /// `[x, y]` of the latest cloud (at most `max_points`).
    pub points: Vec<[f64; 2]>,
    pub points_seq: Option<u64>,
    pub detections: Vec<DetectionView>,
    pub detections_seq: Option<u64>,
}

pub struct ViewState {
    area: [f32; 4],
    trail_len: usize,
    max_points: usize,
    header: Option<(u64, u64, String)>,
    tracks: Vec<TrackView>,
    trails: HashMap<u32, VecDeque<[f64; 2]>>,
    arrivals: VecDeque<Instant>,
    arrival_ms: f64,
    frames: u64,
    points: Vec<[f64; 2]>,
    points_seq: Option<u64>,
    detections: Vec<DetectionView>,
    detections_seq: Option<u64>,
    ended: bool,
    /// Something changed since the last push (the publisher clears it).
    pub dirty: bool,
}

impl ViewState {
    pub fn new(area: [f32; 4], trail_len: usize, max_points: usize) -> Self {
        ViewState {
            area,
            trail_len,
            max_points,
            header: None,
            tracks: Vec::new(),
            trails: HashMap::new(),
            arrivals: VecDeque::new(),
            arrival_ms: 0.0,
            frames: 0,
            points: Vec::new(),
            points_seq: None,
            detections: Vec::new(),
            detections_seq: None,
            ended: false,
            dirty: false,
        }
    }

    pub fn push_tracks(&mut self, msg: &Tracks) {
        let now = Instant::now();
        self.arrivals.push_back(now);
        if self.arrivals.len() > RATE_SAMPLES {
            self.arrivals.pop_front();
        }
        self.arrival_ms = wall_ms();
        self.frames += 1;
        self.header = Some((
            msg.header.seq,
            msg.header.stamp_ns,
            msg.header.frame_id.clone(),
        ));
        // Trails follow ids; an id absent from this frame has ended, so its trail goes too.
        let mut trails = HashMap::with_capacity(msg.tracks.len());
        self.tracks = msg
            .tracks
            .iter()
            .map(|t| {
                let here = [cm(t.position[0]), cm(t.position[1])];
                let mut trail = self.trails.remove(&t.id).unwrap_or_default();
                trail.push_back(here);
                while trail.len() > self.trail_len.max(1) {
                    trail.pop_front();
                }
                let view = TrackView {
                    id: t.id,
                    class: class_name(t.class),
                    state: state_name(t.state),
                    x: here[0],
                    y: here[1],
                    z: cm(t.position[2]),
                    vx: cm(t.velocity[0]),
                    vy: cm(t.velocity[1]),
                    std: [cm(t.position_std[0]), cm(t.position_std[1])],
                    age: t.age,
                    hits: t.hits,
                    // trail = 0 means no trail: only the current position.
                    trail: if self.trail_len == 0 {
                        Vec::new()
                    } else {
                        trail.iter().copied().collect()
                    },
                };
                trails.insert(t.id, trail);
                view
            })
            .collect();
        self.trails = trails;
        self.dirty = true;
    }

    pub fn push_cloud(&mut self, msg: &PointCloud) {
        // Evenly thinned rather than truncated, so a capped cloud still covers the area.
        let step = msg.points.len().div_ceil(self.max_points.max(1)).max(1);
        self.points = msg
            .points
            .iter()
            .step_by(step)
            .map(|p| [cm(p.x), cm(p.y)])
            .collect();
        self.points_seq = Some(msg.header.seq);
        self.dirty = true;
    }

    pub fn push_detections(&mut self, msg: &Detections) {
        self.detections = msg
            .detections
            .iter()
            .map(|d| DetectionView {
                x: cm(d.position[0]),
                y: cm(d.position[1]),
                class: class_name(d.class),
                score: (d.score as f64 * 1000.0).round() / 1000.0,
            })
            .collect();
        self.detections_seq = Some(msg.header.seq);
        self.dirty = true;
    }

    pub fn end(&mut self) {
        self.ended = true;
        self.dirty = true;
    }

    pub fn ended(&self) -> bool {
        self.ended
    }

    /// Tracks messages per second over the recent arrivals (0 when stalled).
    fn fps(&self, now: Instant) -> f64 {
        let recent: Vec<&Instant> = self
            .arrivals
            .iter()
            .filter(|t| now.duration_since(**t) < RATE_WINDOW)
            .collect();
        match (recent.first(), recent.last()) {
            (Some(first), Some(last)) if recent.len() >= 2 => {
                let span = last.duration_since(**first).as_secs_f64();
                if span > 0.0 {
                    ((recent.len() - 1) as f64 / span * 10.0).round() / 10.0
                } else {
                    0.0
                }
            }
            _ => 0.0,
        }
    }

    pub fn snapshot(&self, clients: usize) -> Snapshot {
        let (seq, stamp_ns, frame_id) = self.header.clone().unwrap_or_default();
        Snapshot {
            seq,
            stamp_ns,
            frame_id,
            arrival_ms: self.arrival_ms,
            sent_ms: wall_ms(),
            ended: self.ended,
            area: self.area,
            stats: Stats {
                fps: self.fps(Instant::now()),
                frames: self.frames,
                n_tracks: self.tracks.len(),
                n_points: self.points.len(),
                n_detections: self.detections.len(),
                clients,
            },
            tracks: self.tracks.clone(),
            points: self.points.clone(),
            points_seq: self.points_seq,
            detections: self.detections.clone(),
            detections_seq: self.detections_seq,
        }
    }

    pub fn snapshot_json(&self, clients: usize) -> String {
        serde_json::to_string(&self.snapshot(clients)).expect("a snapshot is plain data")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::schemas::{Class, Header, Point, Track};

    fn frame(seq: u64, tracks: &[(u32, f32)]) -> Tracks {
        Tracks {
            header: crate::tests::header(seq),
            tracks: tracks
                .iter()
                .map(|&(id, x)| Track {
                    id,
                    class: Class::Human,
                    position: [x, 3.0, 1.0],
                    ..Default::default()
                })
                .collect(),
        }
    }

    #[test]
    fn trails_are_capped_and_dropped_with_their_track() {
        let mut s = ViewState::new([-2.5, 2.5, 0.0, 7.0], 3, 100);
        for i in 0..5 {
            s.push_tracks(&frame(i, &[(1, i as f32 * 0.1), (2, 1.0)]));
        }
        let snap = s.snapshot(0);
        assert_eq!(snap.seq, 4);
        assert_eq!(
            snap.tracks[0].trail,
            vec![[0.2, 3.0], [0.3, 3.0], [0.4, 3.0]]
        );
        assert_eq!(snap.tracks[0].class, "human");
        assert_eq!(snap.tracks[0].state, "tentative");
        s.push_tracks(&frame(5, &[(2, 1.0)]));
        s.push_tracks(&frame(6, &[(1, 0.0), (2, 1.0)]));
        // Track 1 vanished for a frame: it comes back without its old trail.
        assert_eq!(s.snapshot(0).tracks[0].trail, vec![[0.0, 3.0]]);
        assert_eq!(s.snapshot(0).stats.frames, 7);
    }

    #[test]
    fn trail_zero_sends_no_trail_and_clouds_are_thinned_evenly() {
        let mut s = ViewState::new([-2.5, 2.5, 0.0, 7.0], 0, 10);
        s.push_tracks(&frame(0, &[(1, 0.0)]));
        assert!(s.snapshot(0).tracks[0].trail.is_empty());
        let points = (0..95)
            .map(|i| Point {
                x: i as f32,
                ..Default::default()
            })
            .collect();
        s.push_cloud(&PointCloud {
            header: Header {
                seq: 9,
                ..Default::default()
            },
            points,
        });
        let snap = s.snapshot(0);
        assert_eq!(snap.points.len(), 10);
        assert_eq!(snap.points[9][0], 90.0);
        assert_eq!(snap.points_seq, Some(9));
    }
}
