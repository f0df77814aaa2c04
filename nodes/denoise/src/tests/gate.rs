use super::at;
use crate::gate::{Gate, is_finite};

fn unit_box(range: Option<(f32, f32)>) -> Gate {
    Gate {
        min: [-1.0, 0.0, -0.5],
        max: [1.0, 2.0, 0.5],
        range,
    }
}

#[test]
fn box_edges_are_inclusive_on_every_axis() {
    let gate = unit_box(None);
    for p in [
        at(-1.0, 1.0, 0.0, 0.0),
        at(1.0, 1.0, 0.0, 0.0),
        at(0.0, 0.0, 0.0, 0.0),
        at(0.0, 2.0, 0.0, 0.0),
    ] {
        assert!(gate.keeps(&p), "{p:?}");
    }
    assert!(gate.keeps(&at(0.0, 1.0, -0.5, 0.0)) && gate.keeps(&at(0.0, 1.0, 0.5, 0.0)));
    // The next float beyond each bound is outside.
    let beyond = [
        at((-1.0f32).next_down(), 1.0, 0.0, 0.0),
        at(1.0f32.next_up(), 1.0, 0.0, 0.0),
        at(0.0, 0.0f32.next_down(), 0.0, 0.0),
        at(0.0, 2.0f32.next_up(), 0.0, 0.0),
        at(0.0, 1.0, (-0.5f32).next_down(), 0.0),
        at(0.0, 1.0, 0.5f32.next_up(), 0.0),
    ];
    for p in beyond {
        assert!(!gate.keeps(&p), "{p:?}");
    }
}

#[test]
fn range_shell_is_inclusive_and_optional() {
    let gate = Gate {
        min: [-10.0; 3],
        max: [10.0; 3],
        range: Some((1.0, 5.0)),
    };
    assert!(gate.keeps(&at(3.0, 4.0, 0.0, 0.0)), "range exactly 5");
    assert!(gate.keeps(&at(0.0, 1.0, 0.0, 0.0)), "range exactly 1");
    assert!(!gate.keeps(&at(3.0, 4.0, 0.01, 0.0)));
    assert!(!gate.keeps(&at(0.0, 0.99, 0.0, 0.0)));
    let no_range = Gate {
        range: None,
        ..gate
    };
    assert!(no_range.keeps(&at(0.0, 0.5, 0.0, 0.0)) && no_range.keeps(&at(9.0, 9.0, 9.0, 0.0)));
}

#[test]
fn huge_coordinates_do_not_overflow_the_range() {
    let gate = Gate {
        min: [f32::MIN; 3],
        max: [f32::MAX; 3],
        range: Some((0.0, f32::MAX)),
    };
    // In f32, 3e38² would be infinite and the point wrongly outside the shell.
    assert!(gate.keeps(&at(3.0e38, 0.0, 0.0, 0.0)));
    assert!(
        !gate.keeps(&at(f32::MAX, f32::MAX, 0.0, 0.0)),
        "range sqrt(2)·MAX exceeds MAX"
    );
}

#[test]
fn every_field_must_be_finite() {
    assert!(is_finite(&at(1.0, 2.0, 3.0, 4.0)));
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert!(!is_finite(&at(bad, 0.0, 0.0, 0.0)));
        assert!(!is_finite(&at(0.0, 0.0, bad, 0.0)));
        assert!(!is_finite(&at(0.0, 0.0, 0.0, bad)));
        assert!(!is_finite(&runtime_sdk::schemas::Point {
            power: bad,
            ..at(0.0, 0.0, 0.0, 0.0)
        }));
    }
}
