//! Stage 2: static clutter. A low-doppler point is clutter when its cell held
//! low-doppler points in at least `min_hits` of the last `window` frames, the current
//! one included. Furniture returns at the same place frame after frame; a walker's
//! slow torso moves on to the next cell within a few frames.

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
}

impl StaticClutter {
    /// `window >= 1`; `cell > 0` (the config validates both).
    pub fn new(speed: f32, cell: f32, window: usize, min_hits: usize) -> Self {
        StaticClutter { speed, cell, window: window.max(1), min_hits, history: VecDeque::new(), hits: HashMap::new() }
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
        let mut cells: Vec<Cell> = points.iter().filter(|p| self.is_slow(p)).map(|p| self.cell_of(p)).collect();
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
        points.iter().map(|p| self.is_slow(p) && self.hits.get(&self.cell_of(p)).is_some_and(|&n| n >= self.min_hits)).collect()
    }

    /// Frames remembered (at most `window`).
    pub fn remembered(&self) -> usize {
        self.history.len()
    }
}
