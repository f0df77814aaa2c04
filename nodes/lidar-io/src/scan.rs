//! Revolution assembly: firings in time order in, one scan per turn of the sensor out.
//!
//! A scan ends where the azimuth wraps, firing by firing — so the points of one packet
//! before and after 0° go to different scans. Firings without a return still count for
//! finding the wrap (callers push every firing, then add the points it produced).

use runtime_sdk::schemas::Point;

/// A drop larger than half a turn is the wrap; smaller ones (jitter, a reordered
/// packet) are not, and stay in the current scan.
const WRAP_DROP_DEG: f64 = 180.0;

#[derive(Clone, Debug, PartialEq)]
pub struct Scan {
    pub points: Vec<Point>,
    /// Time of the scan's first firing.
    pub stamp_ns: u64,
    /// Began and ended at a wrap: a whole revolution. The first and last scans of a
    /// capture usually are not.
    pub complete: bool,
    pub firings: u64,
}

#[derive(Debug, Default)]
pub struct ScanAssembler {
    points: Vec<Point>,
    stamp_ns: Option<u64>,
    firings: u64,
    previous_azimuth: Option<f64>,
    started_at_wrap: bool,
}

impl ScanAssembler {
    pub fn new() -> ScanAssembler {
        ScanAssembler::default()
    }

    /// The next firing, before its points are [`add`](Self::add)ed. Returns the scan
    /// that this firing's wrap completed, if it wrapped.
    pub fn push_firing(&mut self, azimuth_deg: f64, time_ns: u64) -> Option<Scan> {
        let wrapped = self
            .previous_azimuth
            .is_some_and(|previous| azimuth_deg < previous - WRAP_DROP_DEG);
        self.previous_azimuth = Some(azimuth_deg);
        let done = wrapped.then(|| self.take(true));
        if wrapped {
            self.started_at_wrap = true;
        }
        if self.stamp_ns.is_none() {
            self.stamp_ns = Some(time_ns);
        }
        self.firings += 1;
        done
    }

    pub fn add(&mut self, point: Point) {
        self.points.push(point);
    }

    /// End of data: the unfinished scan (partial), or `None` if no firing came since
    /// the last wrap.
    pub fn finish(&mut self) -> Option<Scan> {
        (self.firings > 0).then(|| self.take(false))
    }

    fn take(&mut self, ended_at_wrap: bool) -> Scan {
        let scan = Scan {
            points: std::mem::take(&mut self.points),
            stamp_ns: self.stamp_ns.take().unwrap_or(0),
            complete: self.started_at_wrap && ended_at_wrap,
            firings: self.firings,
        };
        self.firings = 0;
        scan
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(x: f32) -> Point {
        Point {
            x,
            ..Point::default()
        }
    }

    /// Pushes firings at `azimuths`, one point each with x = its index, at time = index.
    fn run(azimuths: &[f64]) -> Vec<Scan> {
        let mut a = ScanAssembler::new();
        let mut scans = Vec::new();
        for (i, &az) in azimuths.iter().enumerate() {
            scans.extend(a.push_firing(az, i as u64));
            a.add(point(i as f32));
        }
        scans.extend(a.finish());
        scans
    }

    fn xs(scan: &Scan) -> Vec<f32> {
        scan.points.iter().map(|p| p.x).collect()
    }

    #[test]
    fn scans_split_exactly_at_the_wrap() {
        let scans = run(&[350.0, 359.9, 359.99, 0.01, 0.2, 180.0, 359.5, 0.1, 5.0]);
        assert_eq!(scans.len(), 3);
        assert_eq!(xs(&scans[0]), [0.0, 1.0, 2.0]);
        assert_eq!(xs(&scans[1]), [3.0, 4.0, 5.0, 6.0]);
        assert_eq!(xs(&scans[2]), [7.0, 8.0]);
        assert_eq!(
            scans.iter().map(|s| s.complete).collect::<Vec<_>>(),
            [false, true, false]
        );
        assert_eq!(
            scans.iter().map(|s| s.stamp_ns).collect::<Vec<_>>(),
            [0, 3, 7]
        );
    }

    #[test]
    fn small_drops_do_not_split_and_firings_without_points_still_find_the_wrap() {
        let mut a = ScanAssembler::new();
        assert!(a.push_firing(10.0, 0).is_none());
        a.add(point(1.0));
        assert!(a.push_firing(9.5, 1).is_none(), "a 0.5° drop is not a wrap");
        assert!(a.push_firing(359.0, 2).is_none());
        let done = a
            .push_firing(0.5, 3)
            .expect("wrap on a firing without return");
        assert_eq!((done.points.len(), done.firings), (1, 3));
        let rest = a.finish().unwrap();
        assert!(rest.points.is_empty() && rest.firings == 1 && !rest.complete);
        assert!(a.finish().is_none(), "nothing after the last finish");
    }
}
