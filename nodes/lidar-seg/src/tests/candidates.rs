use super::{Xorshift, at};
use crate::candidates;
use crate::candidates::{
    CandidateParams, GroundModel, Reject, Tally, select, split_at_gaps, split_at_heads,
};
use runtime_sdk::schemas::{ClusteredCloud, Header, Point};

/// Ground points on z = `level` around the origin, 0.5 m apart, out to 20 m.
fn ground_at(level: f32) -> Vec<[f32; 3]> {
    let mut g = Vec::new();
    for i in -40..=40 {
        for j in -40..=40 {
            g.push([i as f32 * 0.5, j as f32 * 0.5, level]);
        }
    }
    g
}

/// A filled box of points: `n` random points in [lo, hi].
fn solid(lo: [f32; 3], hi: [f32; 3], n: usize, rng: &mut Xorshift) -> Vec<[f32; 3]> {
    (0..n)
        .map(|_| [0, 1, 2].map(|k| rng.range(lo[k], hi[k])))
        .collect()
}

/// A person-like cloud: body 0.5 wide, 0.3 deep, `height` tall, standing on `floor`, at (x, y).
fn person(x: f32, y: f32, floor: f32, height: f32, rng: &mut Xorshift) -> Vec<[f32; 3]> {
    let mut p = solid(
        [x - 0.15, y - 0.25, floor + 0.05],
        [x + 0.15, y + 0.25, floor + height - 0.25],
        150,
        rng,
    );
    // Head: narrower, on top.
    p.extend(solid(
        [x - 0.1, y - 0.1, floor + height - 0.25],
        [x + 0.1, y + 0.1, floor + height],
        30,
        rng,
    ));
    p
}

fn judge_one(points: &[[f32; 3]], ground: &[[f32; 3]]) -> (Vec<i32>, Tally) {
    let model = GroundModel::new(ground, 1.0);
    let mut tally = Tally::default();
    let labels = vec![0; points.len()];
    let (out, _) = select(
        points,
        &labels,
        &model,
        &CandidateParams::default(),
        &mut tally,
    );
    (out, tally)
}

fn rejected_for(points: &[[f32; 3]], ground: &[[f32; 3]]) -> Option<Reject> {
    let (out, tally) = judge_one(points, ground);
    if out.iter().any(|&l| l >= 0) {
        return None;
    }
    tally.rejected.keys().next().copied()
}

#[test]
fn a_person_is_judged_against_the_ground_not_the_sensor() {
    let mut rng = Xorshift(1);
    // KITTI's frame: the sensor 1.73 m up, so the street is at z = -1.73.
    let walker = person(6.0, 1.0, -1.73, 1.75, &mut rng);
    assert_eq!(rejected_for(&walker, &ground_at(-1.73)), None);
    // The same cloud over a ground at z = 0 would float 1.7 m up.
    assert_eq!(rejected_for(&walker, &ground_at(0.0)), Some(Reject::Top));
}

#[test]
fn street_furniture_is_rejected_for_the_reason_that_tells_it_apart() {
    let mut rng = Xorshift(2);
    let g = ground_at(0.0);
    let pole = solid([5.0, 0.0, 0.0], [5.08, 0.08, 2.0], 120, &mut rng);
    assert_eq!(rejected_for(&pole, &g), Some(Reject::Footprint));
    let car = solid([5.0, -1.0, 0.2], [9.2, 0.8, 1.5], 800, &mut rng);
    assert_eq!(rejected_for(&car, &g), Some(Reject::Footprint));
    let crown = solid([5.0, 0.0, 2.2], [6.0, 1.0, 3.2], 300, &mut rng);
    assert_ne!(rejected_for(&crown, &g), None);
    let sign = solid([5.0, 0.0, 1.6], [5.6, 0.05, 2.2], 100, &mut rng);
    assert_eq!(rejected_for(&sign, &g), Some(Reject::Bottom));
    let bush = solid([5.0, 0.0, 0.0], [5.9, 0.9, 0.7], 300, &mut rng);
    assert_eq!(rejected_for(&bush, &g), Some(Reject::Top));
    let bench = solid([5.0, 0.0, 0.3], [5.5, 1.1, 0.95], 300, &mut rng);
    assert_eq!(rejected_for(&bench, &g), Some(Reject::Aspect));
    let tiny = solid([5.0, 0.0, 0.0], [5.3, 0.3, 1.5], 4, &mut rng);
    assert_eq!(rejected_for(&tiny, &g), Some(Reject::TooFewPoints));
    // 8 points at 6 m need 10 · (10/6)² = 28: sparse for its range; at 12 m, 6.9: fine;
    // nearer than 5 m no more than 40 are asked (the voxel grid caps density there).
    let near_sparse = solid([6.0, 0.0, 0.0], [6.3, 0.4, 1.7], 8, &mut rng);
    assert_eq!(rejected_for(&near_sparse, &g), Some(Reject::SparseForRange));
    let far_sparse = solid([12.0, 0.0, 0.0], [12.3, 0.4, 1.7], 8, &mut rng);
    assert_eq!(rejected_for(&far_sparse, &g), None);
    let close = solid([1.2, 0.0, 0.0], [1.5, 0.4, 1.2], 41, &mut rng);
    assert_eq!(rejected_for(&close, &g), None);
}

#[test]
fn max_range_limits_candidates() {
    let mut rng = Xorshift(3);
    let far = person(30.0, 0.0, 0.0, 1.8, &mut rng);
    let ground = ground_at(0.0);
    let model = GroundModel::new(&ground, 1.0);
    let params = CandidateParams {
        max_range: 25.0,
        ground_radius: 20.0,
        ..CandidateParams::default()
    };
    let mut tally = Tally::default();
    let (out, n) = select(&far, &vec![0; far.len()], &model, &params, &mut tally);
    assert_eq!(n, 0);
    assert!(out.iter().all(|&l| l == -1));
    assert_eq!(tally.rejected.get(&Reject::TooFar), Some(&1));
}

#[test]
fn ground_comes_from_near_cells_then_the_plane_then_the_cluster_itself() {
    // A ground sloping 5 % along x, sampled only out to 20 m.
    let sloped: Vec<[f32; 3]> = ground_at(0.0)
        .into_iter()
        .map(|p| [p[0], p[1], 0.05 * p[0]])
        .collect();
    let model = GroundModel::new(&sloped, 1.0);
    let near = model.height_at(8.0, 2.0, 2.0).unwrap();
    assert!((near - 0.4).abs() < 0.06, "{near}");
    // 30 m: no cell within 2 m, so the plane: 1.5.
    let far = model.height_at(30.0, 0.0, 2.0).unwrap();
    assert!((far - 1.5).abs() < 1e-3, "{far}");
    assert_eq!(GroundModel::new(&[], 1.0).height_at(1.0, 1.0, 2.0), None);
    // No ground at all: a person-shaped cluster is judged from its own lowest point.
    let mut rng = Xorshift(4);
    let (out, tally) = judge_one(&person(5.0, 0.0, -1.73, 1.7, &mut rng), &[]);
    assert!(out.iter().all(|&l| l == 0));
    assert_eq!(tally.no_ground, 1);
}

#[test]
fn three_people_side_by_side_are_split_at_their_heads() {
    let mut rng = Xorshift(5);
    let mut group = Vec::new();
    for (k, y) in [-0.6f32, 0.0, 0.6].iter().enumerate() {
        group.extend(person(6.0, *y, 0.0, 1.65 + 0.1 * k as f32, &mut rng));
    }
    let (out, tally) = judge_one(&group, &ground_at(0.0));
    assert_eq!((tally.split, tally.parts, tally.kept), (1, 3, 3));
    // Each person's points in one part: the tallest (y = 0.6) first.
    for (k, expected) in [2, 1, 0].iter().enumerate() {
        let part = &out[k * 180..(k + 1) * 180];
        assert!(
            part.iter().filter(|&&l| l == *expected).count() >= 170,
            "person {k}"
        );
    }
}

#[test]
fn two_people_abreast_within_one_footprint_are_split_but_one_wide_person_is_not() {
    // Far away the range-aware tolerance links two people 0.55 m apart into one cluster
    // 1.05 m wide: it passes the footprint check as one person, yet has two heads.
    let mut rng = Xorshift(9);
    let mut pair = person(17.0, -0.275, 0.0, 1.7, &mut rng);
    pair.extend(person(17.0, 0.275, 0.0, 1.8, &mut rng));
    let (out, tally) = judge_one(&pair, &ground_at(0.0));
    assert_eq!((tally.split, tally.parts, tally.kept), (1, 2, 2));
    let count = |part: &[i32], l: i32| part.iter().filter(|&&x| x == l).count();
    // The taller (second) person's part first.
    assert!(
        count(&out[..180], 1) >= 160,
        "first: {:?}",
        (count(&out[..180], 0), count(&out[..180], 1))
    );
    assert!(
        count(&out[180..], 0) >= 160,
        "second: {:?}",
        (count(&out[180..], 0), count(&out[180..], 1))
    );

    // Off: the pair stays one candidate.
    let params = CandidateParams {
        split_min_width: 0.0,
        ..CandidateParams::default()
    };
    let mut tally = Tally::default();
    let (_, n) = select(
        &pair,
        &vec![0; pair.len()],
        &GroundModel::new(&ground_at(0.0), 1.0),
        &params,
        &mut tally,
    );
    assert_eq!((n, tally.split), (1, 0));

    // One person with a thin 1.3 m post 0.4 m beside: two tops, but the post is no person,
    // so the cluster is kept whole rather than losing the person's other half.
    let mut beside_post = person(8.0, 0.0, 0.0, 1.75, &mut rng);
    beside_post.extend(solid([8.0, 0.65, 0.0], [8.04, 0.69, 1.3], 60, &mut rng));
    let two_tops = split_at_heads(&beside_post, 0.0, &CandidateParams::default());
    assert_eq!(two_tops.len(), 2);
    let (out, tally) = judge_one(&beside_post, &ground_at(0.0));
    assert_eq!((tally.split, tally.kept), (0, 1));
    assert!(out.iter().all(|&l| l == 0));
}

/// A far person as a 16-beam sensor sees them at 17 m: three rings 0.52 m apart, one
/// point every 6 cm across a 0.45 m wide body centred at `y`, its front surface curving
/// back by `bulge` metres to the sides (0: flat, a piece of wall).
fn rings(x: f32, y: f32, bulge: f32) -> Vec<[f32; 3]> {
    let mut p = Vec::new();
    for z in [0.55f32, 1.07, 1.59] {
        for k in 0..8 {
            let side = (k as f32 - 3.5) / 3.5;
            p.push([x + bulge * side * side, y + 0.06 * (k as f32 - 3.5), z]);
        }
    }
    p
}

#[test]
fn two_far_people_in_three_rings_are_cut_at_the_gap_between_them() {
    // No head valley in three flat rings, but 0.17 m of nothing between the bodies.
    let mut pair = rings(17.0, -0.31, 0.12);
    pair.extend(rings(17.0, 0.31, 0.12));
    let p = CandidateParams::default();
    assert!(split_at_heads(&pair, 0.0, &p).is_empty());
    let parts = split_at_gaps(&pair, &p);
    assert_eq!(parts.len(), 2);
    let (out, tally) = judge_one(&pair, &ground_at(0.0));
    assert_eq!((tally.split, tally.kept), (1, 2));
    assert!(out[..24].iter().all(|&l| l == out[0]) && out[24..].iter().all(|&l| l == out[24]));
    assert_ne!(out[0], out[24]);

    // One far person (gaps of 6 cm) is not cut, nor is the pair with split_gap 0, nor a
    // flat piece of wall with the same gap (its parts would pass as thin people).
    assert!(split_at_gaps(&rings(17.0, 0.0, 0.12), &p).is_empty());
    let mut wall = rings(17.0, -0.31, 0.0);
    wall.extend(rings(17.0, 0.31, 0.0));
    let (out, tally) = judge_one(&wall, &ground_at(0.0));
    assert_eq!((tally.split, tally.kept), (0, 1));
    assert!(out.iter().all(|&l| l == 0));
    let off = CandidateParams {
        split_gap: 0.0,
        ..p
    };
    let mut tally = Tally::default();
    let ground = ground_at(0.0);
    let model = GroundModel::new(&ground, 1.0);
    let (_, n) = select(&pair, &vec![0; pair.len()], &model, &off, &mut tally);
    assert_eq!((n, tally.split), (1, 0));
}

#[test]
fn flat_topped_wide_things_are_not_cut_into_person_slices() {
    let mut rng = Xorshift(6);
    // A 1.5 m tall, 4 m long fence / van side with a noisy flat top.
    let fence = solid([5.0, -2.0, 0.0], [5.1, 2.0, 1.5], 2000, &mut rng);
    let p = CandidateParams::default();
    assert!(split_at_heads(&fence, 0.0, &p).is_empty());
    let (out, tally) = judge_one(&fence, &ground_at(0.0));
    assert!(out.iter().all(|&l| l == -1));
    assert_eq!(
        (tally.split, tally.rejected.get(&Reject::Footprint)),
        (0, Some(&1))
    );
}

fn message(points: &[[f32; 3]], labels: Vec<i32>, seq: u64) -> ClusteredCloud {
    ClusteredCloud {
        header: Header {
            seq,
            ..Header::default()
        },
        points: points.iter().map(|p| at(p[0], p[1], p[2])).collect(),
        labels,
        n_clusters: 0,
        eps: 0.3,
    }
}

#[test]
fn the_message_keeps_every_point_in_place_and_renumbers_candidates() {
    let mut rng = Xorshift(7);
    let pole = solid([5.0, 0.0, 0.0], [5.08, 0.08, 2.0], 50, &mut rng);
    let walker = person(6.0, 2.0, 0.0, 1.8, &mut rng);
    let mut xyz = pole.clone();
    xyz.extend(&walker);
    let mut labels = vec![0; pole.len()];
    labels.extend(vec![1; walker.len()]);
    let mut clusters = message(&xyz, labels, 4);
    clusters.points.push(Point {
        x: f32::NAN,
        ..at(0.0, 0.0, 0.0)
    });
    clusters.labels.push(1);
    let g = ground_at(0.0);
    let ground = message(&g, vec![-1; g.len()], 4);
    let mut tally = Tally::default();
    let out = candidates(&clusters, &ground, &CandidateParams::default(), &mut tally).unwrap();
    assert_eq!(out.points.len(), clusters.points.len());
    assert_eq!(out.n_clusters, 1);
    assert!(out.labels[..50].iter().all(|&l| l == -1));
    assert!(out.labels[50..50 + walker.len()].iter().all(|&l| l == 0));
    assert_eq!(
        out.labels.last(),
        Some(&-1),
        "the NaN point is never a candidate"
    );
    let mut bad = clusters.clone();
    bad.labels.pop();
    let err = candidates(&bad, &ground, &CandidateParams::default(), &mut tally).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!(
            "seq 4: `clusters` has {} labels for {} points",
            bad.labels.len(),
            bad.points.len()
        )
    );
}

#[test]
fn bad_config_values_name_the_key() {
    let check = |json: &str| {
        serde_json::from_str::<CandidateParams>(json)
            .map_err(|e| e.to_string())
            .and_then(|p| p.validate())
            .unwrap_err()
    };
    assert_eq!(
        check(r#"{"min_top": -1}"#),
        "config.min_top: must be finite and >= 0 (got -1)"
    );
    assert_eq!(
        check(r#"{"min_top": 2, "max_top": 1.5}"#),
        "config.max_top: must be a finite number >= min_top (2) (got 1.5)"
    );
    assert_eq!(
        check(r#"{"ground_cell": 0}"#),
        "config.ground_cell: must be finite and > 0 (got 0)"
    );
    assert_eq!(
        check(r#"{"min_points": 0}"#),
        "config.min_points: must be >= 1 (got 0)"
    );
    assert!(check(r#"{"min_hight": 1}"#).contains("unknown field `min_hight`"));
}
