//! Config value checks with one wording, so every node's error reads the same:
//! `config.<key>: must be … (got <value>)`. Each returns `Err(message)`; wrap it in a
//! [`crate::NodeError`] where a node's `validate` needs one.

/// A required output path (`config.path`) is set; `hint` says what to set, e.g. "set the
/// CSV file to write, e.g. `path: out/tracks.csv`".
pub fn path_set(path: &std::path::Path, hint: &str) -> Result<(), String> {
    if path.as_os_str().is_empty() {
        Err(format!("config.path: missing; {hint}"))
    } else {
        Ok(())
    }
}

/// Finite (not NaN, not ±∞).
pub fn finite(key: &str, value: f32) -> Result<(), String> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(format!("config.{key}: must be finite (got {value})"))
    }
}

/// Finite and > 0.
pub fn positive(key: &str, value: f32) -> Result<(), String> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "config.{key}: must be finite and > 0 (got {value})"
        ))
    }
}

/// Finite and ≥ 0.
pub fn non_negative(key: &str, value: f32) -> Result<(), String> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(format!(
            "config.{key}: must be finite and >= 0 (got {value})"
        ))
    }
}

/// `keyed![self; a, b]` is `[("a", self.a), ("b", self.b)]`: config keys with their values,
/// each key spelled by its field, so that an error cannot name another key than the field
/// it checked. `keyed![self, "radar."; a]` puts a prefix before each key.
#[macro_export]
macro_rules! keyed {
    ($s:expr; $($field:ident),+ $(,)?) => {
        [$((stringify!($field), $s.$field)),+]
    };
    ($s:expr, $prefix:literal; $($field:ident),+ $(,)?) => {
        [$((concat!($prefix, stringify!($field)), $s.$field)),+]
    };
}

/// `check` (e.g. [`positive`]) of every `(key, value)`: the first failure.
pub fn each(
    values: &[(&str, f32)],
    check: fn(&str, f32) -> Result<(), String>,
) -> Result<(), String> {
    values
        .iter()
        .try_for_each(|&(key, value)| check(key, value))
}

/// Finite and within `low..=high`.
pub fn in_range(key: &str, value: f32, low: f32, high: f32) -> Result<(), String> {
    if value.is_finite() && (low..=high).contains(&value) {
        Ok(())
    } else {
        Err(format!(
            "config.{key}: must be within {low}..={high} (got {value})"
        ))
    }
}

/// A count within `low..=high`.
pub fn count_in(key: &str, value: usize, low: usize, high: usize) -> Result<(), String> {
    if (low..=high).contains(&value) {
        Ok(())
    } else {
        Err(format!(
            "config.{key}: must be within {low}..={high} (got {value})"
        ))
    }
}

/// Both finite and `min <= max`; the error names the larger key.
pub fn ordered(min_key: &str, min: f32, max_key: &str, max: f32) -> Result<(), String> {
    finite(min_key, min)?;
    finite(max_key, max)?;
    if min <= max {
        Ok(())
    } else {
        Err(format!(
            "config.{max_key}: must be >= {min_key} (got {max} < {min})"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keyed_spells_each_key_by_its_field_and_each_checks_them_in_order() {
        struct Radar {
            height: f32,
            wall_x: f32,
        }
        let r = Radar {
            height: 1.5,
            wall_x: -2.0,
        };
        assert_eq!(
            crate::keyed![r; height, wall_x],
            [("height", 1.5), ("wall_x", -2.0)]
        );
        let prefixed = crate::keyed![r, "radar."; wall_x, height];
        assert_eq!(prefixed, [("radar.wall_x", -2.0), ("radar.height", 1.5)]);
        assert_eq!(
            each(&prefixed, positive),
            Err("config.radar.wall_x: must be finite and > 0 (got -2)".into())
        );
        assert_eq!(each(&[("a", 1.0), ("b", 0.0)], non_negative), Ok(()));
    }

    #[test]
    fn each_check_names_the_key_the_rule_and_the_value() {
        assert_eq!(
            finite("a", f32::NAN).unwrap_err(),
            "config.a: must be finite (got NaN)"
        );
        assert_eq!(
            positive("eps", 0.0).unwrap_err(),
            "config.eps: must be finite and > 0 (got 0)"
        );
        assert_eq!(
            positive("eps", f32::INFINITY).unwrap_err(),
            "config.eps: must be finite and > 0 (got inf)"
        );
        assert_eq!(
            non_negative("v", -1.0).unwrap_err(),
            "config.v: must be finite and >= 0 (got -1)"
        );
        assert_eq!(
            in_range("h", 3.0, 0.5, 2.0).unwrap_err(),
            "config.h: must be within 0.5..=2 (got 3)"
        );
        assert_eq!(
            count_in("k", 0, 1, 9).unwrap_err(),
            "config.k: must be within 1..=9 (got 0)"
        );
        assert_eq!(
            ordered("lo", 2.0, "hi", 1.0).unwrap_err(),
            "config.hi: must be >= lo (got 1 < 2)"
        );
        assert_eq!(
            ordered("lo", f32::NAN, "hi", 1.0).unwrap_err(),
            "config.lo: must be finite (got NaN)"
        );
    }

    #[test]
    fn good_values_pass_including_the_bounds() {
        assert!(finite("a", -3.0).is_ok());
        assert!(positive("a", f32::MIN_POSITIVE).is_ok());
        assert!(non_negative("a", 0.0).is_ok());
        assert!(in_range("a", 0.5, 0.5, 2.0).is_ok() && in_range("a", 2.0, 0.5, 2.0).is_ok());
        assert!(count_in("a", 9, 1, 9).is_ok());
        assert!(ordered("lo", 1.0, "hi", 1.0).is_ok());
    }
}
