//! An honest "unknown": a cluster whose features lie far outside what the model was
//! trained on is classed `Unknown` instead of getting a confident answer the model never
//! learned to give (a real board's raw intensity of 194 read as dB made every cluster
//! `Noise` with score 1.0). Counted, and explained once per run with the likely fix.

use std::collections::BTreeMap;

/// A feature value is outside when it lies beyond the training range by more than
/// `margin` × the range's width on either side.
pub struct RangeGate {
    margin: f32,
    ranges: Vec<(f32, f32)>,
    names: Vec<String>,
    /// Clusters looked at and classed Unknown.
    pub seen: u64,
    pub unknown: u64,
    /// Unknown clusters by the first feature that was outside.
    pub by_feature: BTreeMap<String, u64>,
    told: bool,
}

impl RangeGate {
    pub fn new(margin: f32, ranges: Vec<(f32, f32)>, names: Vec<String>) -> Self {
        RangeGate {
            margin,
            ranges,
            names,
            seen: 0,
            unknown: 0,
            by_feature: BTreeMap::new(),
            told: false,
        }
    }

    /// Whether a cluster's features are inside; the first time one is not, also the
    /// message to print.
    pub fn check(&mut self, values: &[f32]) -> (bool, Option<String>) {
        self.seen += 1;
        let Some((i, value)) = self.first_outside(values) else {
            return (true, None);
        };
        self.unknown += 1;
        *self.by_feature.entry(self.names[i].clone()).or_insert(0) += 1;
        if self.told {
            return (false, None);
        }
        self.told = true;
        let (lo, hi) = self.ranges[i];
        let name = &self.names[i];
        (
            false,
            Some(format!(
                "{name} {value} is outside {lo}–{hi}, the range the model was trained on (± {}·width): such clusters are \
                 classed Unknown and counted. Likely fix: {}",
                self.margin,
                fix_for(name)
            )),
        )
    }

    fn first_outside(&self, values: &[f32]) -> Option<(usize, f32)> {
        values
            .iter()
            .zip(&self.ranges)
            .enumerate()
            .find_map(|(i, (&v, &(lo, hi)))| {
                let slack = self.margin * (hi - lo).max(1e-6);
                (!(v >= lo - slack && v <= hi + slack)).then_some((i, v))
            })
    }

    /// `12 of 2,619 clusters Unknown (outside the training ranges: mean_power 12)`.
    pub fn summary(&self) -> Option<String> {
        (self.unknown > 0).then(|| {
            let parts: Vec<String> = self.by_feature.iter().map(|(f, n)| format!("{f} {n}")).collect();
            format!(
                "{} of {} clusters Unknown (outside the training ranges, by first feature outside: {})",
                self.unknown,
                self.seen,
                parts.join(", ")
            )
        })
    }
}

/// What a user changes when this feature is out of range.
fn fix_for(feature: &str) -> &'static str {
    match feature {
        f if f.contains("power") => {
            "set the source's `sensor.power_units` (db, db_tenths, linear) or `sensor.power_scale` / `power_offset` \
             so that power is dB"
        }
        "center_z" | "z_min" | "z_max" => {
            "set the source's `sensor.height` (z is metres above the floor) and `sensor.pitch`"
        }
        "center_x" | "center_y" => {
            "the object is where no training object was; set the graph's `scene` to your room (denoise drops what \
             lies outside it), or use a model trained on position-free features"
        }
        f if f.contains("velocity") => {
            "check that doppler is m/s, positive away (`sensor.invert_doppler`)"
        }
        _ => {
            "check the sensor description (`sensor:`) and the clustering stage's settings for this sensor's point density"
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gate() -> RangeGate {
        let names = vec!["center_z".to_string(), "mean_power".to_string()];
        RangeGate::new(0.5, vec![(0.0, 2.0), (8.0, 25.0)], names)
    }

    #[test]
    fn inside_with_margin_passes_outside_is_told_once() {
        let mut g = gate();
        assert_eq!(g.check(&[1.0, 20.0]), (true, None));
        assert_eq!(
            g.check(&[2.9, 33.0]),
            (true, None),
            "within half a width beyond the range"
        );
        let (inside, message) = g.check(&[1.0, 194.0]);
        assert!(!inside);
        let message = message.unwrap();
        assert!(
            message
                .starts_with("mean_power 194 is outside 8–25, the range the model was trained on"),
            "{message}"
        );
        assert!(
            message.contains("set the source's `sensor.power_units`"),
            "{message}"
        );
        assert_eq!(g.check(&[-3.0, 20.0]), (false, None), "told once per run");
        assert_eq!(
            g.check(&[f32::NAN, 20.0]),
            (false, None),
            "NaN is never inside"
        );
        assert_eq!(
            g.summary().unwrap(),
            "3 of 5 clusters Unknown (outside the training ranges, by first feature outside: center_z 2, mean_power 1)"
        );
    }

    #[test]
    fn shifted_and_scaled_features_are_unknown() {
        // A sensor mounted 3 m higher than declared; raw power ×10.
        let mut g = gate();
        assert!(!g.check(&[1.0 + 3.0, 20.0]).0);
        assert!(!g.check(&[1.0, 20.0 * 10.0]).0);
        assert!(g.summary().is_some());
        assert!(gate().summary().is_none());
    }
}
