//! Steps 2 and 3: raising eps until clustered points outnumber noise, lowering it to
//! split a tall cloud, and the height that step 3 measures.

use super::*;

// ---- Step 2 ----

#[test]
fn eps_rises_until_clustered_points_outnumber_noise() {
    // A grid of spacing 0.15: all noise below eps 0.15, all clustered from there.
    let points = grid(5, 0.15, [0.0, 0.0, 1.0]);
    let raised = raise(&points, &defaults(), 0.05).expect("valid");
    // 0.05 → 0.08 → 0.11 → 0.14 → 0.17.
    assert_eq!(raised.steps, 4);
    assert!((raised.run.eps - 0.17).abs() < 1e-5, "{}", raised.run.eps);
    let (clustered, noise) = clustered_and_noise(&raised.run.clustering.labels);
    assert!(clustered > noise, "{clustered} vs {noise}");
    // Already clustered: no step.
    assert_eq!(raise(&points, &defaults(), 0.2).expect("valid").steps, 0);
}

#[test]
fn a_frame_of_uniform_noise_stops_after_max_raise_steps_or_at_eps_high() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let noise: Vec<[f32; 3]> = (0..40)
        .map(|_| {
            [
                rng.random_range(0.0..30.0),
                rng.random_range(0.0..30.0),
                rng.random_range(0.0..3.0),
            ]
        })
        .collect();
    // eps_high 1 (the default is 0.5): room for all 20 steps.
    let high = DynamicDbscanParams {
        eps_high: 1.0,
        ..defaults()
    };
    let raised = raise(&noise, &high, 0.2).expect("valid");
    assert_eq!(raised.steps, 20);
    assert!((raised.run.eps - 0.8).abs() < 1e-5, "{}", raised.run.eps);
    assert_eq!(raised.run.clustering.n_clusters, 0);
    // Exact binary steps: 0.25 → 0.375 → 0.5 → 0.625 → 0.75 = eps_high, then stop; a
    // step that would overshoot lands on eps_high.
    for (eps_step_up, steps) in [(0.125, 4), (0.4, 2)] {
        let capped = DynamicDbscanParams {
            eps_step_up,
            eps_high: 0.75,
            ..defaults()
        };
        let raised = raise(&noise, &capped, 0.25).expect("valid");
        assert_eq!(
            (raised.steps, raised.run.eps),
            (steps, 0.75),
            "eps_step_up {eps_step_up}"
        );
    }
    // max_raise_steps 0 disables the step.
    let off = DynamicDbscanParams {
        max_raise_steps: 0,
        ..defaults()
    };
    assert_eq!(raise(&noise, &off, 0.2).expect("valid").steps, 0);
}

// ---- Step 3 ----

#[test]
fn a_blob_above_a_tall_person_is_split_off_by_lowering_eps() {
    // A person 0–1.8 m and a small blob 0.4 m above its top (2.2–2.3 m): 2.3 m tall.
    let mut points = column(0.0, 1.8);
    points.extend(column(2.2, 2.3));
    assert!(height(&points) > 1.95);
    let start = run(&points, &unscaled_min_pts_4(), 0.45).expect("valid");
    assert_eq!(
        start.clustering.n_clusters, 1,
        "the 0.4 m gap is within 0.45"
    );
    let lowered = lower(&points, &unscaled_min_pts_4(), start, height(&points)).expect("valid");
    // 0.45 → 0.42 → 0.39 < 0.4: two clusters.
    assert_eq!((lowered.steps, lowered.reverted), (2, false));
    assert!(lowered.run.clustering.n_clusters >= 2);
    let labels = &lowered.run.clustering.labels;
    assert_ne!(
        labels[0],
        labels[labels.len() - 1],
        "person and blob differ"
    );
}

#[test]
fn a_short_cloud_is_left_alone() {
    // The same shape, 1.7 m tall.
    let mut points = column(0.0, 1.2);
    points.extend(column(1.6, 1.7));
    let start = run(&points, &unscaled_min_pts_4(), 0.45).expect("valid");
    assert_eq!(start.clustering.n_clusters, 1);
    let lowered = lower(
        &points,
        &unscaled_min_pts_4(),
        start.clone(),
        height(&points),
    )
    .expect("valid");
    assert_eq!((lowered.steps, lowered.reverted), (0, false));
    assert_eq!(lowered.run, start);
}

#[test]
fn lowering_stops_at_eps_low_and_keeps_the_input_when_it_never_splits() {
    // A uniform 2.5 m column is one cluster down to eps 0.1: lowering cannot split it.
    let points = column(0.0, 2.5);
    let params = DynamicDbscanParams {
        delta_e: 0.125,
        eps_low: 0.125,
        ..unscaled_min_pts_4()
    };
    let start = run(&points, &params, 0.5).expect("valid");
    let lowered = lower(&points, &params, start.clone(), height(&points)).expect("valid");
    // 0.5 → 0.375 → 0.25 → 0.125 = eps_low; 0.0 would be below it.
    assert_eq!((lowered.steps, lowered.reverted), (3, true));
    assert_eq!(lowered.run, start);
    // With the default floats the bound holds too: at most (0.2 − 0.05) / 0.03 = 5 steps.
    let start = run(&points, &unscaled_min_pts_4(), 0.2).expect("valid");
    let lowered = lower(&points, &unscaled_min_pts_4(), start, height(&points)).expect("valid");
    assert!(lowered.steps <= 5, "{}", lowered.steps);
}

// ---- Step 3's height ----

#[test]
fn height_of_clustered_ignores_clutter_and_floor_ghosts() {
    // A 1.7 m walker (dense column) plus a floor ghost at −0.6 m and a clutter point at
    // 2.4 m: the cloud is 3 m tall, the walker 1.7 m.
    let mut points = column(0.0, 1.7);
    points.push([3.0, 3.0, -0.6]);
    points.push([-3.0, 2.0, 2.4]);
    let run = run(&points, &unscaled_min_pts_4(), 0.15).expect("valid");
    assert_eq!(run.clustering.n_clusters, 1);
    assert_eq!(run.clustering.labels[points.len() - 2..], [NOISE, NOISE]);
    assert!((height_for(&points, &run.clustering, HeightOf::Cloud) - 3.0).abs() < 1e-5);
    assert!((height_for(&points, &run.clustering, HeightOf::Clustered) - 1.7).abs() < 1e-5);
    // No cluster: height 0.
    let none = Clustering {
        labels: vec![NOISE; points.len()],
        n_clusters: 0,
        core: vec![false; points.len()],
    };
    assert_eq!(height_for(&points, &none, HeightOf::Clustered), 0.0);
    // The whole algorithm: measured on the clustered points, step 3 leaves the walker
    // alone; measured on the cloud, it lowers eps (and here reverts, the column never
    // splits).
    let clustered = dynamic_dbscan(&points, &unscaled_min_pts_4()).expect("valid");
    assert_eq!(
        (clustered.trace.lower_steps, clustered.n_clusters),
        (0, 1),
        "{:?}",
        clustered.trace
    );
    assert!(clustered.trace.height < 1.95);
    let cloud = DynamicDbscanParams {
        height_of: HeightOf::Cloud,
        ..unscaled_min_pts_4()
    };
    let whole = dynamic_dbscan(&points, &cloud).expect("valid");
    assert!(
        whole.trace.height > 1.95 && whole.trace.lower_steps > 0,
        "{:?}",
        whole.trace
    );
}
