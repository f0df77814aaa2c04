//! Stage 2: static clutter. A low-doppler point is clutter when its cell held
//! low-doppler points in at least `min_hits` of the last `window` frames, the current
//! one included. Furniture returns at the same place frame after frame; a walker's
//! slow torso moves on to the next cell within a few frames.
//!
//! A person who stops is not furniture: with `protect_frames` > 0, a cell next to (or in)
//! one where a moving point was seen in the last `protect_frames` frames is never static,
//! so a walker who halts keeps their points for that long (a real radar's person standing
//! still shows some doppler now and then — breathing, arms — which renews it).
//!
//! Protection has a cost on real boards: a fixed reflector (a lamp, a ceiling fitting, a
//! multipath ghost of the mount) that a walker passes turns into a Human cluster while
//! the walker is near, and one that fades for a few frames needs `min_hits` frames again
//! when it returns (RadHAR train_walk_1: two such spots, present in 500–595 of 600 frames,
//! gave 5 of its 8 Human track ids). With `background_frames` > 0 a cell that was static
//! and unprotected is remembered as background for that many frames: its low-doppler
//! points stay clutter while a walker is near and from the first frame they come back.
//! Only cells that became static before any motion came near are remembered, so a person
//! who stops is still protected; one who stands still long enough to fade joins the
//! background like furniture (their moving points are never removed). Until the window
//! is full, a cell then needs hits in proportion to the frames seen (at least 2), so a
//! reflector present from the first frame is not a Human cluster for the first
//! `min_hits` frames.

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
    background_frames: u64,
    /// Per cell: the last frame it was static as background (only with
    /// `background_frames` > 0).
    background: HashMap<Cell, u64>,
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
            background_frames: 0,
            background: HashMap::new(),
            frame_no: 0,
        }
    }

    /// Cells found static while unprotected stay clutter for this many frames (0 = off).
    pub fn remembering(mut self, frames: u64) -> Self {
        self.background_frames = frames;
        self
    }

    /// Cells remembered as background now.
    pub fn background_cells(&self) -> usize {
        self.background.len()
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
        self.frame_no += 1;
        let now = self.frame_no;
        if self.protect_frames > 0 {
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
        if self.background_frames > 0 {
            let keep = self.background_frames;
            self.background.retain(|_, last| now - *last < keep);
        }
        // With a background memory, a reflector is known from the stream's second frame:
        // until the window is full, a cell needs proportionally fewer hits (at least 2).
        let needed = if self.background_frames > 0 && self.history.len() < self.window {
            (self.min_hits * self.history.len())
                .div_ceil(self.window)
                .max(2)
                .min(self.min_hits)
        } else {
            self.min_hits
        };
        let mut flags = Vec::with_capacity(points.len());
        for p in points {
            if !self.is_slow(p) {
                flags.push(false);
                continue;
            }
            let c = self.cell_of(p);
            let established = self.hits.get(&c).is_some_and(|&n| n >= needed);
            let background = self.background.contains_key(&c);
            let clutter = (established && !self.protected(c)) || background;
            if clutter && established && self.background_frames > 0 {
                self.background.insert(c, now);
            }
            flags.push(clutter);
        }
        flags
    }

    /// Frames remembered (at most `window`).
    pub fn remembered(&self) -> usize {
        self.history.len()
    }
}
