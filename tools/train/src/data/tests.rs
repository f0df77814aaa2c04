use super::*;

#[test]
fn identities_and_subject_split() {
    for (scenario, id) in [
        ("above-p2-circle-slow", Some(2)),
        ("human-w3-straight-x-fast", Some(3)),
        ("drone-d1-diagonal-up-slow", Some(1)),
        ("multi-04", None),
    ] {
        assert_eq!(identity(scenario), id, "{scenario}");
    }
    let ds = Dataset::parse(&synthetic_csv(1, 20)).unwrap();
    let sp = Split::new(&ds, SplitKind::Subject, 1);
    for &i in &sp.test {
        let s = &ds.scenarios[ds.rows[i].scenario];
        assert!(s.starts_with("multi") || identity(s) == Some(3), "{s}");
    }
    for &i in sp.train.iter().chain(&sp.val) {
        assert!(identity(&ds.scenarios[ds.rows[i].scenario]).is_some_and(|d| d != 3));
    }
    assert_eq!(sp.train.len() + sp.val.len() + sp.test.len(), ds.rows.len());
}

#[test]
fn the_feature_set_is_read_off_the_header_and_sets_do_not_mix() {
    let paper = synthetic_csv(1, 20);
    let robust_header = format!(
        "scenario,seq,stamp_ns,cluster_id,object_id,label,purity,{}",
        FeatureSet::Robust.names().join(",")
    );
    let robust = paper.replacen(HEADER, &robust_header, 1);
    let mut ds = Dataset::parse(&paper).unwrap();
    let other = Dataset::parse(&robust).unwrap();
    assert_eq!((ds.set, other.set), (FeatureSet::Paper, FeatureSet::Robust));
    assert_eq!(other.rows.len(), ds.rows.len());
    let err = ds.add_rows(other).unwrap_err();
    assert!(
        err.contains("`robust` feature set") && err.contains("`paper` set"),
        "{err}"
    );
    let neither = paper.replacen("mean_power", "power", 1);
    let err = Dataset::parse(&neither).err().expect("no set");
    assert!(
        err.contains("missing mean_power") && err.contains("missing range_xy"),
        "{err}"
    );
}

#[test]
fn added_noise_rows_keep_their_side_of_the_split_and_their_own_histories() {
    let mut ds = Dataset::parse(&synthetic_csv(1, 20)).unwrap();
    let extra = Dataset::parse(&synthetic_csv(5, 20)).unwrap();
    let extra_noise = extra.rows.iter().filter(|r| r.class == NOISE).count();
    let (n0, s0) = (ds.rows.len(), ds.scenarios.len());
    assert_eq!(ds.add_noise_rows(extra).unwrap(), extra_noise);
    assert!(extra_noise > 0);
    assert!(
        ds.rows[n0..]
            .iter()
            .all(|r| r.class == NOISE && r.scenario >= s0)
    );
    let sp = Split::new(&ds, SplitKind::Subject, 1);
    for &i in sp.test.iter().filter(|&&i| i >= n0) {
        let s = &ds.scenarios[ds.rows[i].scenario];
        assert!(s.starts_with("multi") || identity(s) == Some(3), "{s}");
    }
    let h = ds.histories();
    for chain in &h[n0..ds.rows.len()] {
        assert!(
            chain.iter().all(|&j| j >= n0),
            "an added row chains onto an original one"
        );
    }
}

#[test]
fn histories_follow_the_object() {
    let ds = Dataset::parse(&synthetic_csv(2, 30)).unwrap();
    let h = ds.histories();
    // A walker late in a single-object scene has a full history of walkers of its scene.
    let i = ds
        .rows
        .iter()
        .rposition(|r| r.class == 1 && ds.scenarios[r.scenario].starts_with("human"))
        .unwrap();
    let seqs: Vec<i64> = h[i].iter().map(|&j| ds.rows[j].seq).collect();
    assert!(seqs.windows(2).all(|w| w[0] <= w[1]), "{seqs:?}");
    assert!(
        h[i].iter()
            .all(|&j| ds.rows[j].scenario == ds.rows[i].scenario)
    );
    assert_eq!(*h[i].last().unwrap(), i);
}
