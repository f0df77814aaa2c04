//! Stage 2: static clutter. A low-doppler point is clutter when its cell held
//! low-doppler points in at least `min_hits` of the last `window` frames, the current
//! one included. Furniture returns at the same place frame after frame; a walker's
//! slow torso moves on to the next cell within a few frames.
//!
//! A person who stops is not furniture: with `protect_frames` > 0, a cell next to (or in)
//! one where a moving point was seen in the last `protect_frames` frames is never static,
//! so a walker who halts keeps their points for that long (a real radar's person standing
//! still shows some doppler now and then — breathing, arms — which renews it).

use runtime_sdk::schemas::Point;
use std::collections::{HashMap, VecDeque};

type Cell = [i64; 3];

#[derive(Clone, Debug)]
pub struct StaticClutter {
    speed: f32,
    cell: f32,
    window: usize,
    min_hits: usize,
    /// Per remembered frame (oldest first): its distinct low-doppler cells.
    history: VecDeque<Vec<Cell>>,
    /// Per cell: how many remembered frames hold it. Cells at zero are removed, so the
    /// map stays as small as the window's occupied cells.
    hits: HashMap<Cell, usize>,
    protect_frames: u64,
    /// Per cell: the frame a moving point was last in it (only with `protect_frames` > 0).
    moving: HashMap<Cell, u64>,
    frame_no: u64,
}

impl StaticClutter {
    /// `window >= 1`; `cell > 0` (the config validates both).
    pub fn new(speed: f32, cell: f32, window: usize, min_hits: usize) -> Self {
        StaticClutter {
            speed,
            cell,
            window: window.max(1),
            min_hits,
            history: VecDeque::new(),
            hits: HashMap::new(),
            protect_frames: 0,
            moving: HashMap::new(),
            frame_no: 0,
        }
    }

    /// Cells near a moving point stay non-static for this many frames (0 = off).
    pub fn protecting(mut self, frames: u64) -> Self {
        self.protect_frames = frames;
        self
    }

    /// A moving point was in this cell or one of its 26 neighbours lately.
    fn protected(&self, c: Cell) -> bool {
        if self.protect_frames == 0 {
            return false;
        }
        let near = |d: i64| [-1, 0, 1].map(|o| d.saturating_add(o));
        near(c[0]).iter().any(|&x| {
            near(c[1]).iter().any(|&y| {
                near(c[2])
                    .iter()
                    .any(|&z| self.moving.contains_key(&[x, y, z]))
            })
        })
    }

    fn cell_of(&self, p: &Point) -> Cell {
        // `as` saturates, so huge coordinates land in an edge cell instead of panicking.
        [p.x, p.y, p.z].map(|c| (c as f64 / self.cell as f64).floor() as i64)
    }

    fn is_slow(&self, p: &Point) -> bool {
        p.v.abs() < self.speed
    }

    /// One frame (every frame counts, an empty one too): `true` for each point that is
    /// static clutter. Points are expected finite (the gate removes the others).
    pub fn frame(&mut self, points: &[Point]) -> Vec<bool> {
        if self.protect_frames > 0 {
            self.frame_no += 1;
            let now = self.frame_no;
            let moving: Vec<Cell> = points
                .iter()
                .filter(|p| !self.is_slow(p))
                .map(|p| self.cell_of(p))
                .collect();
            for c in moving {
                self.moving.insert(c, now);
            }
            let keep = self.protect_frames;
            self.moving.retain(|_, last| now - *last < keep);
        }
        let mut cells: Vec<Cell> = points
            .iter()
            .filter(|p| self.is_slow(p))
            .map(|p| self.cell_of(p))
            .collect();
        cells.sort_unstable();
        cells.dedup();
        for &c in &cells {
            *self.hits.entry(c).or_default() += 1;
        }
        self.history.push_back(cells);
        if self.history.len() > self.window
            && let Some(oldest) = self.history.pop_front()
        {
            for c in oldest {
                if let Some(n) = self.hits.get_mut(&c) {
                    *n -= 1;
                    if *n == 0 {
                        self.hits.remove(&c);
                    }
                }
            }
        }
        points
            .iter()
            .map(|p| {
                let c = self.cell_of(p);
                self.is_slow(p)
                    && self.hits.get(&c).is_some_and(|&n| n >= self.min_hits)
                    && !self.protected(c)
            })
            .collect()
    }

    /// Frames remembered (at most `window`).
    pub fn remembered(&self) -> usize {
        self.history.len()
    }
}
