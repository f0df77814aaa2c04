//! KITTI Velodyne frames: little-endian float32 x, y, z, reflectance per point, nothing
//! else (no header), one frame per file.
//!
//! KITTI files hold no NaN or infinity: one means a corrupt or foreign file, so it is an
//! error naming the point, not a point dropped.

use runtime_sdk::schemas::Point;

const POINT_BYTES: usize = 16;
const FIELDS: [&str; 4] = ["x", "y", "z", "reflectance"];

/// The points of one frame's bytes; `name` (the file) goes into every error.
pub fn decode(bytes: &[u8], name: &str) -> Result<Vec<Point>, String> {
    if !bytes.len().is_multiple_of(POINT_BYTES) {
        return Err(format!(
            "{name}: {} bytes is not a multiple of 16 (4 little-endian float32 per point): {} whole points and {} bytes over",
            bytes.len(),
            bytes.len() / POINT_BYTES,
            bytes.len() % POINT_BYTES
        ));
    }
    bytes
        .chunks_exact(POINT_BYTES)
        .enumerate()
        .map(|(index, chunk)| {
            let mut v = [0f32; 4];
            for (k, value) in v.iter_mut().enumerate() {
                *value = f32::from_le_bytes(chunk[4 * k..4 * k + 4].try_into().expect("4 bytes"));
                if !value.is_finite() {
                    return Err(format!(
                        "{name}: point {index} (byte {}): {} is {value}, not a finite number",
                        index * POINT_BYTES + 4 * k,
                        FIELDS[k]
                    ));
                }
            }
            Ok(Point {
                x: v[0],
                y: v[1],
                z: v[2],
                v: 0.0,
                power: v[3],
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bytes(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    #[test]
    fn points_are_read_in_order_with_reflectance_as_power() {
        let points = decode(
            &bytes(&[1.5, -2.0, 0.25, 0.5, 10.0, 20.0, -1.75, 0.0]),
            "a.bin",
        )
        .unwrap();
        assert_eq!(
            points,
            [
                Point {
                    x: 1.5,
                    y: -2.0,
                    z: 0.25,
                    v: 0.0,
                    power: 0.5
                },
                Point {
                    x: 10.0,
                    y: 20.0,
                    z: -1.75,
                    v: 0.0,
                    power: 0.0
                }
            ]
        );
        assert_eq!(decode(&[], "empty.bin").unwrap(), []);
    }

    #[test]
    fn a_size_off_16_or_a_non_finite_value_is_an_error_naming_file_and_point() {
        let mut b = bytes(&[1.0; 8]);
        b.extend_from_slice(&[0; 5]);
        assert_eq!(
            decode(&b, "a.bin").unwrap_err(),
            "a.bin: 37 bytes is not a multiple of 16 (4 little-endian float32 per point): 2 whole points and 5 bytes over"
        );
        let b = bytes(&[1.0, 2.0, 3.0, 0.0, 1.0, f32::NAN, 3.0, 0.0]);
        assert_eq!(
            decode(&b, "b.bin").unwrap_err(),
            "b.bin: point 1 (byte 20): y is NaN, not a finite number"
        );
        let b = bytes(&[1.0, 2.0, 3.0, f32::INFINITY]);
        assert_eq!(
            decode(&b, "c.bin").unwrap_err(),
            "c.bin: point 0 (byte 12): reflectance is inf, not a finite number"
        );
    }
}
