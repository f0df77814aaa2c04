use super::Xorshift;
use crate::normals::estimate;

#[test]
fn a_plane_has_its_normal_and_no_curvature_a_blob_has_curvature() {
    let mut rng = Xorshift(8);
    let plane: Vec<[f32; 3]> = (0..300)
        .map(|_| [rng.range(0.0, 2.0), rng.range(0.0, 2.0), 1.0])
        .collect();
    let s = estimate(&plane, 10);
    assert!(
        s.normals.iter().all(|n| n[2].abs() > 0.9999),
        "{:?}",
        &s.normals[..3]
    );
    assert!(s.curvature.iter().all(|&c| c < 1e-6));
    assert!(s.neighbours_of(7)[0] == 7 && s.neighbours_of(7).len() == 10);
    let blob: Vec<[f32; 3]> = (0..300)
        .map(|_| [0; 3].map(|_| rng.range(0.0, 1.0)))
        .collect();
    let s = estimate(&blob, 30);
    let mean = s.curvature.iter().sum::<f32>() / 300.0;
    assert!(
        mean > 0.15 && s.curvature.iter().all(|&c| c <= 1.0 / 3.0 + 1e-6),
        "mean curvature {mean}"
    );
}

#[test]
fn fewer_points_than_k_and_duplicates_do_not_panic() {
    let s = estimate(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], 30);
    assert_eq!((s.k, s.knn.len()), (2, 4));
    let s = estimate(&[[1.0, 1.0, 1.0]; 5], 3);
    assert!(s.curvature.iter().all(|&c| c == 0.0));
    assert!(estimate(&[], 30).normals.is_empty());
}
