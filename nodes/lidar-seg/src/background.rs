//! Background subtraction on a voxel hash: the first `learn_frames` frames teach which
//! cells the static scene occupies; afterwards, points in those cells are background.
//! The model is frozen once learnt (a scene that changes later needs a restart).

use std::collections::{HashMap, HashSet};

#[derive(Clone, Debug, PartialEq)]
pub struct BackgroundParams {
    pub learn_frames: usize,
    /// Cubic cell size (m).
    pub cell: f32,
    /// Learning frames a cell must be occupied in to be background.
    pub min_hits: usize,
    /// 1: background cells also claim their 26 neighbours, absorbing range noise
    /// across a cell border; 0: cells only.
    pub dilate: u8,
}

type Cell = [i64; 3];

pub struct Background {
    params: BackgroundParams,
    /// Learning frames each cell was occupied in.
    hits: HashMap<Cell, usize>,
    frames_seen: usize,
    /// Filled when learning ends.
    background: HashSet<Cell>,
}

/// One frame's verdict.
#[derive(Clone, Debug, PartialEq)]
pub enum Frame {
    /// Still learning (this frame was learnt from); nothing is judged yet.
    Learning,
    /// Per point: inside a background cell.
    Judged(Vec<bool>),
}

impl Background {
    /// From validated parameters.
    pub fn new(params: BackgroundParams) -> Self {
        Background {
            params,
            hits: HashMap::new(),
            frames_seen: 0,
            background: HashSet::new(),
        }
    }

    fn cell_of(&self, p: &[f32; 3]) -> Cell {
        // `as` saturates, so huge coordinates share an edge cell instead of panicking.
        p.map(|c| (c as f64 / self.params.cell as f64).floor() as i64)
    }

    pub fn is_learning(&self) -> bool {
        self.frames_seen < self.params.learn_frames
    }

    /// Background cells, dilation included (0 while learning).
    pub fn background_cells(&self) -> usize {
        self.background.len()
    }

    /// Learn from or judge one frame of finite points.
    pub fn frame(&mut self, xyz: &[[f32; 3]]) -> Frame {
        if !self.is_learning() {
            return Frame::Judged(
                xyz.iter()
                    .map(|p| self.background.contains(&self.cell_of(p)))
                    .collect(),
            );
        }
        // A cell counts once per frame however many points it holds.
        let occupied: HashSet<Cell> = xyz.iter().map(|p| self.cell_of(p)).collect();
        for cell in occupied {
            *self.hits.entry(cell).or_default() += 1;
        }
        self.frames_seen += 1;
        if !self.is_learning() {
            self.freeze();
        }
        Frame::Learning
    }

    fn freeze(&mut self) {
        let reach = self.params.dilate as i64;
        let hits = std::mem::take(&mut self.hits);
        for (cell, _) in hits.into_iter().filter(|(_, h)| *h >= self.params.min_hits) {
            for dx in -reach..=reach {
                for dy in -reach..=reach {
                    for dz in -reach..=reach {
                        let [x, y, z] = cell;
                        self.background.insert([
                            x.saturating_add(dx),
                            y.saturating_add(dy),
                            z.saturating_add(dz),
                        ]);
                    }
                }
            }
        }
    }
}
