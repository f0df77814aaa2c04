use super::{line_cloud, object, pt, truth};
use crate::labels::{DRONE, HUMAN, Majority, NOISE, class_label, majorities};
use runtime_sdk::schemas::Class;

#[test]
fn majority_object_and_purity() {
    let m = majorities(&line_cloud(1, &[0, 0, 0, -1, 1]), &[2, 2, -1, 2, -1]);
    assert_eq!(
        m[&0],
        Majority {
            object_id: 2,
            count: 2,
            total: 3
        }
    );
    assert!((m[&0].purity() - 2.0 / 3.0).abs() < 1e-7);
    // The noise point of cluster −1 is not a cluster; cluster 1 is all clutter.
    assert_eq!(m.keys().copied().collect::<Vec<_>>(), [0, 1]);
    assert_eq!(
        m[&1],
        Majority {
            object_id: NOISE,
            count: 1,
            total: 1
        }
    );
    assert_eq!(m[&1].purity(), 1.0);
}

#[test]
fn ties_go_to_the_smaller_id_so_noise_wins() {
    let m = majorities(&line_cloud(1, &[0, 0, 0, 0]), &[3, 1, 3, 1]);
    assert_eq!(m[&0].object_id, 1);
    let m = majorities(&line_cloud(1, &[0, 0, 0, 0]), &[0, -1, -1, 0]);
    assert_eq!(
        m[&0],
        Majority {
            object_id: NOISE,
            count: 2,
            total: 4
        }
    );
    // Any id below −1 is noise too, and counts with −1.
    let m = majorities(&line_cloud(1, &[0, 0, 0]), &[-5, -1, 4]);
    assert_eq!(
        m[&0],
        Majority {
            object_id: NOISE,
            count: 2,
            total: 3
        }
    );
}

#[test]
fn only_finite_points_count() {
    let mut c = line_cloud(1, &[0, 0, 0]);
    c.points[0] = pt(f32::NAN, 0.0, 0.0, 0.0, 0.0);
    c.points[1] = pt(0.0, 0.0, 0.0, f32::INFINITY, 0.0);
    let m = majorities(&c, &[5, 5, 6]);
    assert_eq!(
        m[&0],
        Majority {
            object_id: 6,
            count: 1,
            total: 1
        }
    );
}

#[test]
fn classes_map_to_the_paper_labels() {
    let t = truth(
        1,
        &[],
        vec![
            object(0, Class::Drone),
            object(1, Class::Human),
            object(2, Class::NonHuman),
        ],
    );
    assert_eq!(class_label(&t, 0), Some(DRONE));
    assert_eq!(class_label(&t, 1), Some(HUMAN));
    assert_eq!(class_label(&t, NOISE), Some(NOISE));
    assert_eq!(class_label(&t, 2), None);
    assert_eq!(class_label(&t, 9), None);
}
