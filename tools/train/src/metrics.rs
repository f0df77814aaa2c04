//! Confusion matrix and the scores derived from it.

use serde::Serialize;

use crate::data::{CLASSES, N_CLASSES};

/// `m[true][predicted]` counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Confusion {
    pub m: [[usize; N_CLASSES]; N_CLASSES],
}

#[derive(Clone, Debug, Serialize)]
pub struct ClassScores {
    pub class: &'static str,
    pub precision: f32,
    pub recall: f32,
    pub f1: f32,
    pub support: usize,
}

fn ratio(a: usize, b: usize) -> f32 {
    if b == 0 { 0.0 } else { a as f32 / b as f32 }
}

impl Confusion {
    pub fn add(&mut self, truth: usize, pred: usize) {
        self.m[truth][pred] += 1;
    }

    pub fn total(&self) -> usize {
        self.m.iter().flatten().sum()
    }

    pub fn accuracy(&self) -> f32 {
        ratio((0..N_CLASSES).map(|c| self.m[c][c]).sum(), self.total())
    }

    /// Mean recall over the classes present in the truth.
    pub fn balanced_accuracy(&self) -> f32 {
        let present: Vec<f32> = self
            .classes()
            .iter()
            .filter(|c| c.support > 0)
            .map(|c| c.recall)
            .collect();
        present.iter().sum::<f32>() / present.len().max(1) as f32
    }

    pub fn classes(&self) -> Vec<ClassScores> {
        (0..N_CLASSES)
            .map(|c| {
                let tp = self.m[c][c];
                let support = self.m[c].iter().sum();
                let predicted = (0..N_CLASSES).map(|t| self.m[t][c]).sum();
                let (precision, recall) = (ratio(tp, predicted), ratio(tp, support));
                let f1 = if precision + recall > 0.0 {
                    2.0 * precision * recall / (precision + recall)
                } else {
                    0.0
                };
                ClassScores {
                    class: CLASSES[c],
                    precision,
                    recall,
                    f1,
                    support,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scores() {
        let c = Confusion {
            m: [[8, 2, 0], [0, 5, 5], [0, 0, 0]],
        };
        assert_eq!(c.accuracy(), 13.0 / 20.0);
        assert!((c.balanced_accuracy() - 0.65).abs() < 1e-6); // (0.8 + 0.5) / 2, noise absent
        let s = c.classes();
        assert!((s[1].precision - 5.0 / 7.0).abs() < 1e-6);
        assert_eq!(s[2].f1, 0.0);
    }
}
