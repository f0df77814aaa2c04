use crate::path::Path;

#[test]
fn ping_pong_turns_back_at_the_ends() {
    let path = Path::ping_pong(&[[0.0, 0.0], [4.0, 0.0]], 1.0, 0.0);
    let out = path.at(1.0);
    assert_eq!((out.xy, out.velocity), ([1.0, 0.0], [1.0, 0.0]));
    let back = path.at(5.0);
    assert!(
        (back.xy[0] - 3.0).abs() < 1e-5 && back.velocity == [-1.0, 0.0],
        "{back:?}"
    );
    assert!((back.heading.abs() - std::f32::consts::PI).abs() < 1e-5);
    assert!(
        (path.at(8.5).xy[0] - 0.5).abs() < 1e-5,
        "a full cycle is 8 s"
    );
}

#[test]
fn loops_turn_at_corners_and_close() {
    let square = Path::looped(&[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]], 2.0, 1.0);
    let corner = square.at(1.5); // 1 m start + 3 m walked: the end of the second side
    assert!(
        (corner.xy[0] - 2.0).abs() < 1e-5 && (corner.xy[1] - 2.0).abs() < 1e-5,
        "{corner:?}"
    );
    let last_side = square.at(3.0); // 7 m: half-way down the closing side
    assert!(
        last_side.xy[0].abs() < 1e-5
            && (last_side.xy[1] - 1.0).abs() < 1e-5
            && last_side.velocity == [0.0, -2.0]
    );
    let lap = square.at(4.0);
    assert!(
        (lap.xy[0] - 1.0).abs() < 1e-5 && lap.xy[1].abs() < 1e-5,
        "an 8 m lap in 4 s comes back: {lap:?}"
    );
}

#[test]
fn zero_speed_stands_facing_the_second_point() {
    let stand = Path::ping_pong(&[[5.0, 1.0], [5.0, 3.0]], 0.0, 0.0);
    let pose = stand.at(12.0);
    assert_eq!(
        (pose.xy, pose.velocity, pose.walked),
        ([5.0, 1.0], [0.0, 0.0], 0.0)
    );
    assert!((pose.heading - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
}
