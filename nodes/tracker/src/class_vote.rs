//! A track's class: a smoothed vote of its detections' classes.
//!
//! Each class keeps a score sum. At every hit all sums are multiplied by `decay` and the
//! detection's score is added to its class (Unknown detections vote for nothing). The
//! track takes the class with the largest sum, with hysteresis: once it has a class it
//! changes only when another sum exceeds its own by the factor `hysteresis`. With
//! decay 0.9 a steady human track holds a sum near 10·score, so one confident drone
//! detection (sum ≈ 1) cannot flip it; a track born with a wrong class corrects itself
//! after a few frames.

use runtime_sdk::schemas::Class;

/// Classes that can win a vote (Unknown is the absence of one).
const VOTING: [Class; 4] = [Class::Noise, Class::Human, Class::Drone, Class::NonHuman];

#[derive(Clone, Debug, Default, PartialEq)]
pub struct ClassVote {
    sums: [f64; 4],
    class: Class,
}

fn index(class: Class) -> Option<usize> {
    VOTING.iter().position(|&c| c == class)
}

impl ClassVote {
    /// One detection of `class` with classifier `score` (clamped to [0, 1]; non-finite → 0).
    pub fn add(&mut self, class: Class, score: f32, decay: f64, hysteresis: f64) {
        for s in &mut self.sums {
            *s *= decay;
        }
        let score = if score.is_finite() {
            f64::from(score).clamp(0.0, 1.0)
        } else {
            0.0
        };
        if let Some(i) = index(class) {
            self.sums[i] += score;
        }
        // The strongest challenger; ties go to the earlier class in VOTING.
        let best = (0..VOTING.len())
            .filter(|&i| Some(i) != index(self.class))
            .fold(None, |acc: Option<usize>, i| match acc {
                Some(a) if self.sums[a] >= self.sums[i] => Some(a),
                _ => Some(i),
            });
        let Some(best) = best else { return };
        let challenger = self.sums[best];
        let switch = match index(self.class) {
            None => challenger > 0.0,
            Some(current) => challenger > hysteresis * self.sums[current],
        };
        if switch {
            self.class = VOTING[best];
        }
    }

    pub fn class(&self) -> Class {
        self.class
    }

    /// Share of the current class in all sums (0 for Unknown or no votes).
    pub fn confidence(&self) -> f64 {
        let total: f64 = self.sums.iter().sum();
        match index(self.class) {
            Some(i) if total > 0.0 => self.sums[i] / total,
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vote(seq: &[(Class, f32)]) -> ClassVote {
        let mut v = ClassVote::default();
        for &(c, s) in seq {
            v.add(c, s, 0.9, 1.5);
        }
        v
    }

    #[test]
    fn first_vote_decides_and_unknown_votes_for_nothing() {
        assert_eq!(vote(&[]).class(), Class::Unknown);
        assert_eq!(vote(&[(Class::Unknown, 0.9)]).class(), Class::Unknown);
        assert_eq!(vote(&[(Class::Unknown, 0.9)]).confidence(), 0.0);
        let v = vote(&[(Class::Drone, 0.7)]);
        assert_eq!(v.class(), Class::Drone);
        assert_eq!(v.confidence(), 1.0);
    }

    #[test]
    fn one_wrong_frame_does_not_flip_a_human() {
        let mut seq = vec![(Class::Human, 0.8); 10];
        seq.push((Class::Drone, 1.0));
        seq.push((Class::Drone, 1.0));
        let v = vote(&seq);
        assert_eq!(v.class(), Class::Human);
        assert!(
            v.confidence() > 0.5 && v.confidence() < 1.0,
            "{}",
            v.confidence()
        );
    }

    #[test]
    fn a_wrong_start_is_corrected_with_hysteresis() {
        // Drone 0.9 once, then humans at 0.8: drone sum 0.9·0.9ᵏ, human sum grows; the
        // switch needs human > 1.5 · drone: after 2 humans 0.8·1.9 = 1.52 > 1.5·0.729.
        let mut v = vote(&[(Class::Drone, 0.9)]);
        v.add(Class::Human, 0.8, 0.9, 1.5);
        assert_eq!(v.class(), Class::Drone);
        v.add(Class::Human, 0.8, 0.9, 1.5);
        assert_eq!(v.class(), Class::Human);
    }

    #[test]
    fn alternating_classes_do_not_flicker() {
        let mut v = ClassVote::default();
        let mut changes = 0;
        let mut last = Class::Unknown;
        for i in 0..40 {
            let c = if i % 2 == 0 {
                Class::Human
            } else {
                Class::Drone
            };
            v.add(c, 0.9, 0.9, 1.5);
            if v.class() != last {
                changes += 1;
                last = v.class();
            }
        }
        assert_eq!(changes, 1, "only the first decision");
    }

    #[test]
    fn bad_scores_are_clamped() {
        let v = vote(&[(Class::Human, f32::NAN)]);
        assert_eq!(v.class(), Class::Unknown);
        let v = vote(&[(Class::Human, 7.0), (Class::Drone, 1.0)]);
        assert_eq!(v.class(), Class::Human);
    }
}
