//! One complete packet (`totalPacketLen` bytes from its magic word) → a [`Frame`], or
//! the reason it cannot be one. The layouts are described in the parent module.

use super::{
    COMMON_HEADER, Frame, Layout, PLATFORM_XWR14XX, PointFormat, Reason, SDK3_HEADER, TLV_POINTS, TLV_SIDE_INFO,
};
use runtime_sdk::schemas::Point;

/// A larger xyzQFormat leaves no room for coordinates beyond a few cm: corruption.
const MAX_Q_FORMAT: u16 = 24;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Format {
    pub header_len: usize,
    pub points: PointFormat,
}

pub(super) fn resolve(layout: Layout, version: u32, platform: u32) -> Format {
    let (header_len, points) = match layout {
        Layout::Sdk3 => (SDK3_HEADER, PointFormat::Float),
        Layout::Iwr1443 => (COMMON_HEADER, PointFormat::QFormat),
        Layout::Auto if version >> 24 >= 3 => (SDK3_HEADER, PointFormat::Float),
        Layout::Auto if platform == PLATFORM_XWR14XX => (COMMON_HEADER, PointFormat::QFormat),
        Layout::Auto => (SDK3_HEADER, PointFormat::QFormat),
    };
    Format { header_len, points }
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

fn f32_at(b: &[u8], at: usize) -> f32 {
    f32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

/// One complete frame region (`b.len()` == totalPacketLen) → the frame and how many
/// non-finite points were left out.
pub(super) fn parse(b: &[u8], format: Format, doppler_resolution: Option<f32>) -> Result<(Frame, u64), Reason> {
    let num_detected = u32_at(b, 28);
    let mut points: Option<Vec<Point>> = None;
    let mut snr: Option<Vec<f32>> = None;
    let mut off = format.header_len;
    for _ in 0..u32_at(b, 32) {
        if off + 8 > b.len() {
            return Err(Reason::BadTlv);
        }
        let (kind, len) = (u32_at(b, off), u32_at(b, off + 4) as usize);
        let body = off + 8;
        let end = body.checked_add(len).filter(|&e| e <= b.len()).ok_or(Reason::BadTlv)?;
        let payload = &b[body..end];
        match (kind, format.points) {
            (TLV_POINTS, _) if points.is_some() => return Err(Reason::BadTlv),
            (TLV_POINTS, PointFormat::Float) => points = Some(float_points(payload, num_detected)?),
            (TLV_POINTS, PointFormat::QFormat) => points = Some(q_points(payload, num_detected, doppler_resolution)?),
            (TLV_SIDE_INFO, PointFormat::Float) => {
                if !len.is_multiple_of(4) || snr.is_some() {
                    return Err(Reason::BadTlv);
                }
                snr =
                    Some(payload.chunks_exact(4).map(|c| f32::from(i16::from_le_bytes([c[0], c[1]])) * 0.1).collect());
            }
            _ => {}
        }
        off = end;
    }
    let mut points = points.unwrap_or_default();
    let missing_side_info = format.points == PointFormat::Float && !points.is_empty() && snr.is_none();
    if let Some(snr) = snr {
        if snr.len() != points.len() {
            return Err(Reason::PointCount);
        }
        points.iter_mut().zip(snr).for_each(|(p, db)| p.power = db);
    }
    let before = points.len();
    points.retain(|p| [p.x, p.y, p.z, p.v, p.power].iter().all(|v| v.is_finite()));
    let frame = Frame {
        version: u32_at(b, 8),
        platform: u32_at(b, 16),
        frame_number: u32_at(b, 20),
        sub_frame: (format.header_len == SDK3_HEADER).then(|| u32_at(b, 36)),
        format: format.points,
        num_detected,
        missing_doppler: format.points == PointFormat::QFormat && doppler_resolution.is_none() && !points.is_empty(),
        points,
        missing_side_info,
        total_len: b.len(),
    };
    let non_finite = (before - frame.points.len()) as u64;
    Ok((frame, non_finite))
}

fn float_points(payload: &[u8], num_detected: u32) -> Result<Vec<Point>, Reason> {
    if !payload.len().is_multiple_of(16) {
        return Err(Reason::BadTlv);
    }
    if (payload.len() / 16) as u64 != u64::from(num_detected) {
        return Err(Reason::PointCount);
    }
    let point = |c: &[u8]| Point { x: f32_at(c, 0), y: f32_at(c, 4), z: f32_at(c, 8), v: f32_at(c, 12), power: 0.0 };
    Ok(payload.chunks_exact(16).map(point).collect())
}

fn q_points(payload: &[u8], num_detected: u32, doppler_resolution: Option<f32>) -> Result<Vec<Point>, Reason> {
    if payload.len() < 4 || !(payload.len() - 4).is_multiple_of(12) {
        return Err(Reason::BadTlv);
    }
    let (n, q) = (u16_at(payload, 0), u16_at(payload, 2));
    if usize::from(n) != (payload.len() - 4) / 12 || u32::from(n) != num_detected {
        return Err(Reason::PointCount);
    }
    if q > MAX_Q_FORMAT {
        return Err(Reason::QFormat);
    }
    let scale = 1.0 / (1u32 << q) as f32;
    let coord = |c: &[u8], at: usize| f32::from(i16::from_le_bytes([c[at], c[at + 1]])) * scale;
    let point = |c: &[u8]| Point {
        x: coord(c, 6),
        y: coord(c, 8),
        z: coord(c, 10),
        v: f32::from(i16::from_le_bytes([c[2], c[3]])) * doppler_resolution.unwrap_or(0.0),
        power: 10.0 * (f32::from(u16_at(c, 4)) + 1.0).log10(),
    };
    Ok(payload[4..].chunks_exact(12).map(point).collect())
}
