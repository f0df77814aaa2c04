use runtime_sdk::schemas::PointCloud;

/// Running statistics over a stream of clouds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CloudSummary {
    pub frames: u64,
    pub points: u64,
    pub empty_frames: u64,
    pub min_points: Option<usize>,
    pub max_points: usize,
    pub power: Option<(f32, f32)>,
    pub doppler: Option<(f32, f32)>,
}

fn widen(range: &mut Option<(f32, f32)>, x: f32) {
    let (lo, hi) = range.get_or_insert((x, x));
    *lo = lo.min(x);
    *hi = hi.max(x);
}

impl CloudSummary {
    pub fn add(&mut self, cloud: &PointCloud) {
        let n = cloud.points.len();
        self.frames += 1;
        self.points += n as u64;
        self.empty_frames += (n == 0) as u64;
        self.min_points = Some(self.min_points.map_or(n, |m| m.min(n)));
        self.max_points = self.max_points.max(n);
        for p in &cloud.points {
            widen(&mut self.power, p.power);
            widen(&mut self.doppler, p.v);
        }
    }

    pub fn mean_points(&self) -> f64 {
        if self.frames == 0 {
            0.0
        } else {
            self.points as f64 / self.frames as f64
        }
    }
}

impl std::fmt::Display for CloudSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let range =
            |r: Option<(f32, f32)>| r.map_or("-".to_string(), |(a, b)| format!("{a:.2}..{b:.2}"));
        write!(
            f,
            "{} frames, {:.1} points/frame (min {}, max {}), {} empty, power {}, doppler {} m/s",
            self.frames,
            self.mean_points(),
            self.min_points.unwrap_or(0),
            self.max_points,
            self.empty_frames,
            range(self.power),
            range(self.doppler)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::schemas::{Header, Point};

    fn cloud(powers: &[f32]) -> PointCloud {
        PointCloud {
            header: Header::default(),
            points: powers
                .iter()
                .map(|&power| Point {
                    power,
                    v: -power,
                    ..Point::default()
                })
                .collect(),
        }
    }

    #[test]
    fn counts_and_ranges() {
        let mut s = CloudSummary::default();
        s.add(&cloud(&[1.0, 5.0]));
        s.add(&cloud(&[]));
        s.add(&cloud(&[3.0, -2.0, 4.0, 0.0]));
        assert_eq!((s.frames, s.points, s.empty_frames), (3, 6, 1));
        assert_eq!((s.min_points, s.max_points), (Some(0), 4));
        assert_eq!(s.power, Some((-2.0, 5.0)));
        assert_eq!(s.doppler, Some((-5.0, 2.0)));
        assert!((s.mean_points() - 2.0).abs() < 1e-9);
    }
}
