use super::build::*;
use super::*;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn laser_0_at_90_degrees_and_10_m_is_on_the_x_axis_15_degrees_down() {
    let mut p = packet(azimuths(9000, 40), MODE_STRONGEST, 1234);
    set_echo(&mut p, 0, 0, 5000, 77);
    let packet = decode(&p).unwrap();
    let f = packet.firings[0];
    assert_eq!((f.laser, f.azimuth_deg, f.offset_us), (0, 90.0, 0.0));
    assert_eq!(
        f.first,
        Echo {
            distance: 5000,
            reflectivity: 77
        }
    );
    assert_eq!(f.first.range_m(), 10.0);
    let [x, y, z] = position(f.first.range_m(), f.laser, f.azimuth_deg);
    // cos 15° = 0.9659258262890683, sin 15° = 0.25881904510252074.
    assert!(close(x, 9.659258262890683), "{x}");
    assert!(y.abs() < 1e-9, "{y}");
    assert!(close(z, -2.5881904510252074), "{z}");
    assert_eq!(
        (packet.mode, packet.product, packet.timestamp_us),
        (PacketMode::Strongest, PRODUCT_VLP16, 1234)
    );
}

/// The VLP-16 User Manual's laser table (Velodyne 63-9243, "Laser ID, vertical angle"),
/// copied here rather than read from [`ELEVATION_DEG`], so a wrong constant fails.
const MANUAL_VERTICAL_ANGLE_DEG: [(usize, f64); 16] = [
    (0, -15.0),
    (1, 1.0),
    (2, -13.0),
    (3, 3.0),
    (4, -11.0),
    (5, 5.0),
    (6, -9.0),
    (7, 7.0),
    (8, -7.0),
    (9, 9.0),
    (10, -5.0),
    (11, 11.0),
    (12, -3.0),
    (13, 13.0),
    (14, -1.0),
    (15, 15.0),
];

#[test]
fn every_laser_decodes_at_the_manuals_vertical_angle() {
    for (laser, angle) in MANUAL_VERTICAL_ANGLE_DEG {
        let mut p = packet(azimuths(0, 40), MODE_STRONGEST, 0);
        set_echo(&mut p, 0, laser, 5000, 1); // 10 m
        let f = decode(&p)
            .unwrap()
            .firings
            .into_iter()
            .find(|f| f.laser == laser && f.first.distance > 0)
            .expect("the echo's firing");
        let [x, y, z] = position(f.first.range_m(), f.laser, f.azimuth_deg);
        let elevation = z.atan2((x * x + y * y).sqrt()).to_degrees();
        assert!(
            close(elevation, angle),
            "laser {laser}: {elevation}° (manual {angle}°)"
        );
    }
}

#[test]
fn azimuth_and_time_are_interpolated_within_and_between_sequences() {
    let p = packet(azimuths(1000, 40), MODE_LAST, 0);
    let f = decode(&p).unwrap().firings;
    assert_eq!(f.len(), 12 * 32);
    // Block 0, second sequence, laser 0: half the gap of 0.40°, 55.296 µs later.
    assert!(close(f[16].azimuth_deg, 10.20));
    assert!(close(f[16].offset_us, 55.296));
    // Block 0, first sequence, laser 15: 15 × 2.304 µs of 110.592 µs for 0.40°.
    assert!(close(
        f[15].azimuth_deg,
        10.0 + 0.40 * 15.0 * 2.304 / 110.592
    ));
    assert!(close(f[15].offset_us, 34.56));
    // Block 3 starts at its own azimuth, 3 block periods in.
    assert!(close(f[3 * 32].azimuth_deg, 11.20));
    assert!(close(f[3 * 32].offset_us, 3.0 * 110.592));
}

#[test]
fn the_last_block_reuses_the_previous_gap_and_azimuths_wrap_below_360() {
    let p = packet(azimuths(35_800, 40), MODE_STRONGEST, 0);
    let f = decode(&p).unwrap().firings;
    // Block 5 is at 358.00 + 2.00 = 0.00°; block 11 at 2.40°, its second sequence 2.60°.
    assert!(close(f[5 * 32].azimuth_deg, 0.0));
    assert!(close(f[11 * 32 + 16].azimuth_deg, 2.60));
    // Block 4's second sequence: 359.60 + 0.20.
    assert!(close(f[4 * 32 + 16].azimuth_deg, 359.80));
    assert!(f.iter().all(|f| (0.0..360.0).contains(&f.azimuth_deg)));
}

#[test]
fn dual_packets_pair_blocks_at_one_azimuth_last_then_strongest() {
    let az: [u16; BLOCKS] = std::array::from_fn(|b| 2000 + (b / 2) as u16 * 40);
    let mut p = packet(az, MODE_DUAL, 0);
    set_echo(&mut p, 2, 5, 1000, 10); // position 1, laser 5: last return
    set_echo(&mut p, 3, 5, 600, 90); // its strongest return
    let packet = decode(&p).unwrap();
    assert_eq!(packet.mode, PacketMode::Dual);
    assert_eq!(packet.firings.len(), 6 * 32);
    let f = packet.firings[32 + 5];
    assert_eq!(
        (f.first.distance, f.second.map(|e| e.distance)),
        (1000, Some(600))
    );
    assert!(close(f.azimuth_deg, 20.40 + 0.40 * 5.0 * 2.304 / 110.592));
    assert!(close(f.offset_us, 110.592 + 5.0 * 2.304));
}

#[test]
fn bad_packets_are_errors_naming_the_block_and_byte() {
    let good = packet(azimuths(0, 40), MODE_STRONGEST, 0);
    assert_eq!(decode(&good[..1000]), Err(PacketError::Length(1000)));

    let mut bad_flag = good.clone();
    bad_flag[300] = 0xDD;
    let err = decode(&bad_flag).unwrap_err();
    assert_eq!(
        err,
        PacketError::Flag {
            block: 3,
            offset: 300,
            found: [0xDD, 0xEE]
        }
    );
    assert_eq!(
        err.to_string(),
        "block 3 (payload byte 300) starts DD EE, not the block flag FF EE"
    );

    let mut bad_azimuth = good.clone();
    bad_azimuth[702..704].copy_from_slice(&36_000u16.to_le_bytes());
    assert_eq!(
        decode(&bad_azimuth).unwrap_err().to_string(),
        "block 7 (payload byte 702) has azimuth 36000, above 35999 (359.99°)"
    );

    let mut bad_mode = good.clone();
    bad_mode[1204] = 0x40;
    assert!(
        decode(&bad_mode)
            .unwrap_err()
            .to_string()
            .starts_with("return-mode byte (payload byte 1204) is 0x40")
    );

    let bad_time = packet(azimuths(0, 40), MODE_STRONGEST, 3_600_000_000);
    assert_eq!(
        decode(&bad_time),
        Err(PacketError::Timestamp {
            offset: 1200,
            value: 3_600_000_000
        })
    );

    let dual = packet(azimuths(0, 40), MODE_DUAL, 0);
    assert_eq!(
        decode(&dual),
        Err(PacketError::DualAzimuths {
            block: 0,
            even: 0,
            odd: 40
        })
    );
}
