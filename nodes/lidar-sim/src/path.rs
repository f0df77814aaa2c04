//! Where a mover is at time t: a polyline on the floor walked at constant speed, either
//! back and forth (`PingPong`: straight lines, approach-and-return) or round (`Loop`:
//! closed polygons, so the mover turns at every corner).

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    PingPong,
    Loop,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    pub points: Vec<[f32; 2]>,
    pub mode: Mode,
    /// Metres per second along the path; 0 stands still at the start.
    pub speed: f32,
    /// Distance along the path already walked at t = 0 (m), so movers of one scene
    /// do not all start at a corner.
    pub start: f32,
}

/// Position, velocity and heading (rad, direction of travel) on the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub xy: [f32; 2],
    pub velocity: [f32; 2],
    pub heading: f32,
    /// Distance walked so far (drives the gait).
    pub walked: f32,
}

impl Path {
    pub fn ping_pong(points: &[[f32; 2]], speed: f32, start: f32) -> Path {
        Path {
            points: points.to_vec(),
            mode: Mode::PingPong,
            speed,
            start,
        }
    }
    pub fn looped(points: &[[f32; 2]], speed: f32, start: f32) -> Path {
        Path {
            points: points.to_vec(),
            mode: Mode::Loop,
            speed,
            start,
        }
    }

    /// The segments walked, in order (a loop closes back to its first point).
    fn segments(&self) -> Vec<([f32; 2], [f32; 2])> {
        let mut segs: Vec<_> = self.points.windows(2).map(|w| (w[0], w[1])).collect();
        if self.mode == Mode::Loop && self.points.len() > 2 {
            segs.push((self.points[self.points.len() - 1], self.points[0]));
        }
        segs
    }

    pub fn at(&self, t: f32) -> Pose {
        let segs = self.segments();
        let lengths: Vec<f32> = segs
            .iter()
            .map(|(a, b)| (b[0] - a[0]).hypot(b[1] - a[1]))
            .collect();
        let total: f32 = lengths.iter().sum();
        let walked = self.start + self.speed * t;
        if total <= 0.0 {
            let xy = self.points.first().copied().unwrap_or([0.0, 0.0]);
            return Pose {
                xy,
                velocity: [0.0, 0.0],
                heading: 0.0,
                walked,
            };
        }
        // Along the polyline, and whether we are on the way back (ping-pong).
        let (mut s, backwards) = match self.mode {
            Mode::Loop => (walked.rem_euclid(total), false),
            Mode::PingPong => {
                let s = walked.rem_euclid(2.0 * total);
                if s <= total {
                    (s, false)
                } else {
                    (2.0 * total - s, true)
                }
            }
        };
        for (i, ((a, b), len)) in segs.iter().zip(&lengths).enumerate() {
            if s <= *len || i + 1 == segs.len() {
                let f = if *len > 0.0 { (s / len).min(1.0) } else { 0.0 };
                let xy = [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f];
                let sign = if backwards { -1.0 } else { 1.0 };
                let dir = if *len > 0.0 {
                    [(b[0] - a[0]) / len * sign, (b[1] - a[1]) / len * sign]
                } else {
                    [1.0, 0.0]
                };
                let velocity = [dir[0] * self.speed, dir[1] * self.speed];
                return Pose {
                    xy,
                    velocity,
                    heading: dir[1].atan2(dir[0]),
                    walked,
                };
            }
            s -= len;
        }
        // Not reached: the last segment always matches.
        Pose {
            xy: self.points[0],
            velocity: [0.0, 0.0],
            heading: 0.0,
            walked,
        }
    }

    /// Bounds of the floor area the path covers (for the room-fit check).
    pub fn bounds(&self) -> ([f32; 2], [f32; 2]) {
        let mut lo = [f32::INFINITY; 2];
        let mut hi = [f32::NEG_INFINITY; 2];
        for p in &self.points {
            for i in 0..2 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        (lo, hi)
    }
}
