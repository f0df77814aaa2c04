use super::Xorshift;
use crate::background::{Background, BackgroundParams, Frame};

fn params() -> BackgroundParams {
    BackgroundParams {
        learn_frames: 5,
        cell: 0.2,
        min_hits: 4,
        dilate: 0,
    }
}

/// A floor and a wall, re-sampled every frame (the points differ, the surfaces do not),
/// `per_cell` points per occupied cell on average. The surfaces sit mid-cell (z 0.1,
/// x 6.1): their ±0.02 m noise does not cross a cell border.
fn static_scene(per_cell: f32, rng: &mut Xorshift) -> Vec<[f32; 3]> {
    let floor = (per_cell * 900.0) as usize; // 6 m × 6 m of 0.2 m cells
    let wall = (per_cell * 360.0) as usize; // 6 m × 2.4 m
    let mut xyz: Vec<[f32; 3]> = (0..floor)
        .map(|_| {
            [
                rng.range(0.0, 6.0),
                rng.range(0.0, 6.0),
                0.1 + rng.range(-0.02, 0.02),
            ]
        })
        .collect();
    xyz.extend((0..wall).map(|_| {
        [
            6.1 + rng.range(-0.02, 0.02),
            rng.range(0.0, 6.0),
            rng.range(0.0, 2.4),
        ]
    }));
    xyz
}

/// A person-sized column of points at (x, y).
fn mover(x: f32, y: f32, rng: &mut Xorshift) -> Vec<[f32; 3]> {
    (0..200)
        .map(|_| {
            [
                x + rng.range(-0.2, 0.2),
                y + rng.range(-0.2, 0.2),
                rng.range(0.3, 1.8),
            ]
        })
        .collect()
}

#[test]
fn after_learning_only_the_movers_points_remain() {
    let mut rng = Xorshift(3);
    let mut model = Background::new(params());
    for frame in 0..5 {
        assert!(model.is_learning());
        // A mover crosses the scene during learning too: 1 m per frame, so no cell holds
        // it in 4 of 5 frames.
        let mut xyz = static_scene(8.0, &mut rng);
        xyz.extend(mover(0.5 + frame as f32, 1.0, &mut rng));
        assert_eq!(model.frame(&xyz), Frame::Learning);
    }
    assert!(!model.is_learning());
    for step in 0..3 {
        let scene = static_scene(8.0, &mut rng);
        let person = mover(1.0 + step as f32 * 1.5, 3.0 + step as f32 * 0.5, &mut rng);
        let xyz: Vec<[f32; 3]> = scene.iter().chain(&person).copied().collect();
        let Frame::Judged(is_background) = model.frame(&xyz) else {
            panic!("learning ended")
        };
        // The mover's feet (z ≥ 0.3) are two cell layers above the floor's.
        let kept_static = is_background[..scene.len()].iter().filter(|b| !**b).count();
        let kept_mover = is_background[scene.len()..].iter().filter(|b| !**b).count();
        // A cell of ~8 points is empty in a frame with probability e^-8; missing it in
        // 2 of 5 learning frames is rarer still.
        assert_eq!(kept_static, 0, "step {step}");
        assert_eq!(kept_mover, person.len(), "step {step}");
    }
}

#[test]
fn dilation_absorbs_static_points_in_cells_learning_missed() {
    let mut rng = Xorshift(9);
    let mut plain = Background::new(params());
    let mut dilated = Background::new(BackgroundParams {
        dilate: 1,
        ..params()
    });
    // Sparse (1.5 points per cell): some cells are missed in 2 of the 5 learning frames.
    for _ in 0..5 {
        let xyz = static_scene(1.5, &mut rng);
        plain.frame(&xyz);
        dilated.frame(&xyz);
    }
    let xyz = static_scene(1.5, &mut rng);
    let kept = |m: &mut Background| match m.frame(&xyz) {
        Frame::Judged(b) => b.iter().filter(|b| !**b).count(),
        Frame::Learning => panic!("still learning"),
    };
    let (plain_kept, dilated_kept) = (kept(&mut plain), kept(&mut dilated));
    // ~30 % of cells reach 4 of 5 hits at 1.5 points per cell; dilation leaves only
    // cells whose every neighbour was missed too.
    assert!(plain_kept > 300, "{plain_kept}");
    assert!(
        dilated_kept * 50 < plain_kept,
        "{dilated_kept} of {plain_kept}"
    );
    assert!(dilated.background_cells() > plain.background_cells());
}

#[test]
fn min_hits_decides_what_is_background() {
    // A box present in 2 of 5 learning frames: background with min_hits 2, not with 3.
    let box_at = [[1.05, 1.05, 1.05]];
    for (min_hits, expected) in [(2, true), (3, false)] {
        let mut model = Background::new(BackgroundParams {
            min_hits,
            ..params()
        });
        for frame in 0..5 {
            model.frame(if frame < 2 { &box_at } else { &[] });
        }
        assert_eq!(
            model.frame(&box_at),
            Frame::Judged(vec![expected]),
            "min_hits {min_hits}"
        );
    }
}

#[test]
fn huge_coordinates_and_empty_frames_do_not_panic() {
    let mut model = Background::new(BackgroundParams {
        learn_frames: 1,
        min_hits: 1,
        dilate: 1,
        ..params()
    });
    model.frame(&[[f32::MAX, -f32::MAX, 0.0]]);
    assert_eq!(
        model.frame(&[[f32::MAX, -f32::MAX, 0.0], [0.0, 0.0, 0.0]]),
        Frame::Judged(vec![true, false])
    );
    assert_eq!(model.frame(&[]), Frame::Judged(vec![]));
}
