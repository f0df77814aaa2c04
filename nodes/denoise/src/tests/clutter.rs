use super::at;
use crate::clutter::StaticClutter;
use runtime_sdk::schemas::Point;

/// Cell 1 m, |v| < 0.2 is slow, static when held in 3 of the last 4 frames.
fn filter() -> StaticClutter {
    StaticClutter::new(0.2, 1.0, 4, 3)
}

fn chair() -> Point {
    at(0.5, 3.5, 0.5, 0.01)
}

#[test]
fn a_persistent_slow_point_becomes_clutter_at_the_min_hits_frame() {
    let mut f = filter();
    assert_eq!(f.frame(&[chair()]), [false]);
    assert_eq!(f.frame(&[chair()]), [false]);
    assert_eq!(f.frame(&[chair()]), [true], "third frame of three: clutter");
    // Same cell, slightly moved, in the same frame as a fast point in the same cell.
    let fast = Point { v: 1.5, ..chair() };
    assert_eq!(
        f.frame(&[at(0.9, 3.1, 0.2, -0.1), fast]),
        [true, false],
        "a fast point is never clutter"
    );
}

#[test]
fn speed_threshold_is_strict_and_fast_points_leave_no_history() {
    let mut f = filter();
    let at_threshold = Point { v: 0.2, ..chair() };
    for _ in 0..5 {
        assert_eq!(f.frame(&[at_threshold]), [false]);
    }
    assert_eq!(
        f.frame(&[chair()]),
        [false],
        "the fast frames did not count as hits"
    );
}

#[test]
fn hits_slide_out_of_the_window() {
    let mut f = filter();
    // Pattern hit, miss, hit, hit: 3 of the last 4 → clutter on the fourth frame.
    assert_eq!(f.frame(&[chair()]), [false]);
    assert_eq!(f.frame(&[]), Vec::<bool>::new());
    assert_eq!(f.frame(&[chair()]), [false]);
    assert_eq!(f.frame(&[chair()]), [true]);
    // Fifth frame: the first hit has left the window (miss, hit, hit, hit) → still 3.
    assert_eq!(f.frame(&[chair()]), [true]);
    // Four empty frames evict everything; the cell starts from zero again.
    for _ in 0..4 {
        f.frame(&[]);
    }
    assert_eq!(f.remembered(), 4);
    assert_eq!(f.frame(&[chair()]), [false]);
    assert_eq!(f.frame(&[chair()]), [false]);
}

#[test]
fn an_old_hit_outside_the_window_does_not_count() {
    let mut f = filter();
    // hit, miss, miss, hit, hit: at frame 5 the window is frames 2–5 (miss, miss, hit,
    // hit), 2 hits; the first hit would make 3 but has been evicted.
    for points in [vec![chair()], vec![], vec![], vec![chair()]] {
        f.frame(&points);
    }
    assert_eq!(f.frame(&[chair()]), [false]);
}

#[test]
fn many_points_in_one_cell_count_once_per_frame() {
    let mut f = filter();
    let crowd = vec![chair(); 10];
    assert!(f.frame(&crowd).iter().all(|c| !c));
    assert!(
        f.frame(&crowd).iter().all(|c| !c),
        "10 points are still one hit of this frame"
    );
    assert!(f.frame(&crowd).iter().all(|&c| c));
}

#[test]
fn cells_split_at_floor_boundaries_and_huge_coordinates_are_safe() {
    let mut f = StaticClutter::new(0.2, 1.0, 2, 2);
    // -0.5 and 0.5 are in different 1 m cells (floor, not truncation towards zero).
    f.frame(&[at(-0.5, 0.0, 0.0, 0.0)]);
    assert_eq!(f.frame(&[at(0.5, 0.0, 0.0, 0.0)]), [false]);
    let huge = at(f32::MAX, -f32::MAX, 1.0e30, 0.0);
    f.frame(&[huge]);
    assert_eq!(f.frame(&[huge]), [true], "saturated cells still work");
}

#[test]
fn a_person_who_stops_is_protected_for_protect_frames_then_fades_like_furniture() {
    // A walker arrives at (1.5, 3.5) moving, then stands still (slow) for 12 frames;
    // furniture at the chair's cell, 3 m away, is slow all along.
    let mut f = filter().protecting(6);
    let walker_moving = at(1.5, 3.5, 1.0, 0.8);
    let walker_still = at(1.6, 3.4, 1.0, 0.02);
    let chair_far = at(-1.5, 3.5, 0.5, 0.01);
    assert_eq!(f.frame(&[walker_moving, chair_far]), [false, false]);
    let mut walker = Vec::new();
    let mut chair = Vec::new();
    for _ in 0..12 {
        let out = f.frame(&[walker_still, chair_far]);
        walker.push(out[0]);
        chair.push(out[1]);
    }
    // The chair is clutter from its third slow frame on; the walker only once the moving
    // point is 6 frames old.
    assert_eq!(
        chair,
        [
            false, true, true, true, true, true, true, true, true, true, true, true
        ]
    );
    assert_eq!(
        walker,
        [
            false, false, false, false, false, true, true, true, true, true, true, true
        ]
    );
    // Without protection the walker is clutter like the chair.
    let mut plain = filter();
    plain.frame(&[walker_moving]);
    let out: Vec<bool> = (0..4).map(|_| plain.frame(&[walker_still])[0]).collect();
    assert_eq!(
        out,
        [false, false, true, true],
        "clutter from its third slow frame"
    );
}

#[test]
fn a_background_cell_stays_clutter_while_a_walker_passes_and_after_a_gap() {
    // A fixed reflector at the chair's cell, static from its third frame; then a walker
    // moves right next to it (protection), then the reflector fades for 3 frames and
    // returns.
    let walker = at(1.2, 3.5, 0.5, 0.9);
    let run = |background: u64| {
        let mut f = filter().protecting(6).remembering(background);
        let mut out = Vec::new();
        for _ in 0..3 {
            out.push(f.frame(&[chair()])[0]);
        }
        for _ in 0..3 {
            out.push(f.frame(&[chair(), walker])[0]);
        }
        for _ in 0..8 {
            f.frame(&[]);
        }
        out.push(f.frame(&[chair()])[0]);
        (out, f.background_cells())
    };
    let (without, _) = run(0);
    assert_eq!(
        without,
        [false, false, true, false, false, false, false],
        "protection and the gap bring it back"
    );
    let (with, cells) = run(30);
    assert_eq!(
        with,
        [false, true, true, true, true, true, true],
        "remembered as background (and known from frame 2)"
    );
    assert_eq!(cells, 1);
    // The memory lapses: after more than `background_frames` frames it starts from zero.
    let mut f = filter().remembering(5);
    for _ in 0..3 {
        f.frame(&[chair()]);
    }
    for _ in 0..5 {
        f.frame(&[]);
    }
    assert_eq!(f.background_cells(), 0);
    assert_eq!(f.frame(&[chair()]), [false]);
}

#[test]
fn a_person_who_stops_is_not_background_while_protected() {
    // The walker arrives moving and stands still: the cell is protected when it becomes
    // established, so it is not remembered, and the walker's slow points are kept.
    let mut f = filter().protecting(6).remembering(100);
    let walker_moving = at(1.5, 3.5, 1.0, 0.8);
    let walker_still = at(1.6, 3.4, 1.0, 0.02);
    f.frame(&[walker_moving]);
    for _ in 0..4 {
        assert_eq!(f.frame(&[walker_still]), [false]);
    }
    assert_eq!(f.background_cells(), 0);
}

#[test]
fn with_a_background_memory_the_first_frames_need_proportionally_fewer_hits() {
    // Window 20, min_hits 10: without memory the reflector is clutter from frame 10; with
    // it, from frame 2 (2 of 2 seen), while a single first-frame point is not.
    let frames_until_clutter = |background: u64| {
        let mut f = StaticClutter::new(0.2, 1.0, 20, 10).remembering(background);
        (1..=20).find(|_| f.frame(&[chair()])[0])
    };
    assert_eq!(frames_until_clutter(0), Some(10));
    assert_eq!(frames_until_clutter(100), Some(2));
    let mut f = StaticClutter::new(0.2, 1.0, 20, 10).remembering(100);
    assert_eq!(f.frame(&[chair()]), [false], "one frame is never static");
}
