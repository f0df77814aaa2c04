//! Frame times from the export's timestamp columns, and whether they are fine enough to
//! stamp frames with (the visualizer prints `Abs Time` as `1.6171e+09`: one value for
//! minutes on end).

/// A nonzero frame-to-frame step this long or longer is no frame period.
const COARSE_NS: u64 = 1_000_000_000;

/// A number in `ns_per_unit` (integer or decimal, exponent allowed) as nanoseconds.
/// Plain decimals are exact: epoch seconds with ms (`1617100000.950`) have more digits
/// than an f64 holds once in nanoseconds.
pub(super) fn parse_stamp(text: &str, ns_per_unit: u64) -> Option<u64> {
    let (int, frac) = text.split_once('.').unwrap_or((text, ""));
    let digits = |t: &str| t.bytes().all(|b| b.is_ascii_digit());
    if !int.is_empty() && digits(int) && digits(frac) && frac.len() <= 18 {
        let whole = int.parse::<u64>().ok()?.checked_mul(ns_per_unit)?;
        let scale = 10u128.pow(frac.len() as u32);
        let part = if frac.is_empty() { 0 } else { frac.parse::<u128>().ok()? };
        let part = (part * ns_per_unit as u128 + scale / 2) / scale;
        return whole.checked_add(part as u64);
    }
    let v: f64 = text.parse().ok()?;
    let ns = v * ns_per_unit as f64;
    (ns.is_finite() && ns >= 0.0 && ns < u64::MAX as f64).then(|| ns.round() as u64)
}

/// year, month, day, hour, minute, second (fractions allowed) as ns since 1970 (UTC; the
/// exports do not say their time zone, and only differences matter here). A two-digit
/// year is 20yy.
pub(super) fn parse_date_time(fields: [&str; 6]) -> Option<u64> {
    let int = |t: &str| -> Option<i64> {
        let v: f64 = t.parse().ok()?;
        (v.is_finite() && v.fract() == 0.0 && v.abs() < 1e6).then_some(v as i64)
    };
    let [year, month, day, hour, minute] = [0, 1, 2, 3, 4].map(|i| int(fields[i]));
    let (mut year, month, day, hour, minute) = (year?, month?, day?, hour?, minute?);
    let second: f64 = fields[5].parse().ok().filter(|s: &f64| (0.0..61.0).contains(s))?;
    if (0..100).contains(&year) {
        year += 2000;
    }
    let ok = (1970..=9999).contains(&year)
        && (1..=12).contains(&month)
        && (1..=days_in_month(year, month)).contains(&day)
        && (0..24).contains(&hour)
        && (0..60).contains(&minute);
    if !ok {
        return None;
    }
    let seconds = ((days_from_civil(year, month, day) * 24 + hour) * 60 + minute) * 60;
    Some(seconds as u64 * 1_000_000_000 + (second * 1e9).round() as u64)
}

fn is_leap(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

fn days_in_month(y: i64, m: i64) -> i64 {
    match m {
        2 if is_leap(y) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Days from 1970-01-01 (Howard Hinnant's algorithm).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The step between two values as printed, in the column's unit: `1.6171e+09` → 1e5,
/// `1617100000` → 1, `12.25` → 0.01.
pub(super) fn printed_resolution(text: &str) -> Option<f64> {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], text[i + 1..].parse::<i32>().ok()?),
        None => (text, 0),
    };
    let decimals = mantissa.find('.').map_or(0, |i| mantissa.len() - i - 1) as i32;
    mantissa.parse::<f64>().ok()?;
    Some(10f64.powi(exponent - decimals))
}

/// `10^5 s`, `1 s`, `10 s`, `0.5 s`.
fn seconds_text(s: f64) -> String {
    let k = s.log10().round();
    if (s - 10f64.powf(k)).abs() < 1e-9 * s && k >= 2.0 { format!("10^{k} s") } else { format!("{s} s") }
}

/// Why the stamps cannot time frames, or `None` when they can: most frame-to-frame steps
/// must be nonzero, their median below a second, and the printed values fine enough.
/// `resolution_s`: the step of the values as printed, in seconds; `sample`: how they
/// are printed, for the message.
pub(super) fn too_coarse(stamps: &[u64], resolution_s: Option<f64>, sample: &str) -> Option<String> {
    if let Some(r) = resolution_s
        && r >= 1.0
    {
        return Some(format!("has {} resolution ({sample})", seconds_text(r)));
    }
    let steps: Vec<u64> = stamps.windows(2).map(|w| w[0].abs_diff(w[1])).collect();
    let mut nonzero: Vec<u64> = steps.iter().copied().filter(|&d| d > 0).collect();
    if steps.is_empty() {
        return None;
    }
    if nonzero.len() * 2 <= steps.len() {
        return Some(format!("changes in only {} of the first {} frame steps", nonzero.len(), steps.len()));
    }
    nonzero.sort_unstable();
    let median = nonzero[nonzero.len() / 2];
    (median >= COARSE_NS).then(|| format!("steps by {} s (median) from frame to frame", median as f64 / 1e9))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_become_epoch_nanoseconds() {
        assert_eq!(parse_date_time(["1970", "1", "1", "0", "0", "0"]), Some(0));
        // 2021-03-31 12:34:56.5 UTC = 1617194096.5 s.
        assert_eq!(parse_date_time(["2021", "3", "31", "12", "34", "56.5"]), Some(1_617_194_096_500_000_000));
        assert_eq!(parse_date_time(["21", "03", "31", "12", "34", "56.5"]), Some(1_617_194_096_500_000_000));
        assert_eq!(parse_date_time(["2024", "2", "29", "0", "0", "0"]), Some(1_709_164_800_000_000_000));
        for bad in
            [["2023", "2", "29", "0", "0", "0"], ["2021", "13", "1", "0", "0", "0"], ["2021", "1", "1", "24", "0", "0"]]
        {
            assert_eq!(parse_date_time(bad), None, "{bad:?}");
        }
        assert_eq!(parse_date_time(["2021", "1", "1", "0", "0", "NaN"]), None);
        assert_eq!(parse_date_time(["1e300", "1", "1", "0", "0", "0"]), None);
    }

    #[test]
    fn decimals_are_exact_and_exponents_read() {
        let s = 1_000_000_000;
        assert_eq!(parse_stamp("1617100000.950", s), Some(1_617_100_000_950_000_000));
        assert_eq!(parse_stamp("1.6171e+09", s), Some(1_617_100_000_000_000_000));
        assert_eq!(parse_stamp("12.5", 1_000_000), Some(12_500_000));
        assert_eq!(parse_stamp("0.0000000004", s), Some(0));
        for bad in ["-5", "abc", "", "1e400", "NaN", "18446744073709551616"] {
            assert_eq!(parse_stamp(bad, 1_000_000), None, "{bad}");
        }
    }

    #[test]
    fn resolution_is_read_from_the_printed_value() {
        assert_eq!(printed_resolution("1.6171e+09"), Some(1e5));
        assert_eq!(printed_resolution("1617100000"), Some(1.0));
        assert_eq!(printed_resolution("12.25"), Some(0.01));
        assert_eq!(printed_resolution("abc"), None);
        assert_eq!(seconds_text(1e5), "10^5 s");
        assert_eq!(seconds_text(1.0), "1 s");
    }

    #[test]
    fn stamps_are_too_coarse_when_they_do_not_step_with_the_frames() {
        let ms = 1_000_000u64;
        let fine: Vec<u64> = (0..17).map(|i| i * 100 * ms).collect();
        assert_eq!(too_coarse(&fine, Some(0.001), "1000"), None);
        assert_eq!(too_coarse(&[5; 17], Some(1e-3), "5").unwrap(), "changes in only 0 of the first 16 frame steps");
        assert_eq!(
            too_coarse(&[5; 17], Some(1e5), "printed as 1.6171e+09").unwrap(),
            "has 10^5 s resolution (printed as 1.6171e+09)"
        );
        let slow: Vec<u64> = (0..17).map(|i| i * 2_000 * ms).collect();
        assert!(too_coarse(&slow, Some(0.001), "0").unwrap().starts_with("steps by 2 s"));
        // Pairs of frames 1 ms apart, then 58 ms: bursty, but fine.
        let bursty: Vec<u64> = (0..17).map(|i| (i / 2) * 60 * ms + (i % 2) * ms).collect();
        assert_eq!(too_coarse(&bursty, Some(1e-9), "0"), None);
        assert_eq!(too_coarse(&[7], None, "7"), None);
    }
}
