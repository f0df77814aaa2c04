//! The reader on files written here the way `runtime record` writes them, plus damaged
//! and foreign files: routing, order, versions, truncation, undecodable messages.

use super::*;

#[test]
fn replays_every_message_byte_for_byte_to_the_port_of_its_schema() {
    let (_dir, path) = tmp();
    write(&path, &std_channels(), &frames(5), None);
    let mut r = open(&path, &[]).unwrap();
    assert_eq!(
        (r.order, r.total, r.notes.len()),
        (Order::LogTime, 10, 0),
        "{:?}",
        r.notes
    );
    let got = drain(&mut r);
    assert_eq!(got.len(), 10);
    for (i, (port, t, bytes)) in got.iter().enumerate() {
        let seq = i as u64 / 2;
        assert_eq!(*t, seq * 100_000_000);
        let want = if i % 2 == 0 {
            schemas::encode(&cloud(seq, *t))
        } else {
            schemas::encode(&truth(seq, *t))
        };
        assert_eq!((*port, bytes), (i % 2, &want.unwrap()), "message {i}");
    }
    assert!(r.take_warnings().is_empty());
    let summary = r.summary();
    assert!(summary.contains("10 messages replayed in log-time order (cloud 5 ← source/cloud, truth 5 ← source/truth)"), "{summary}");
}

#[test]
fn messages_come_in_log_time_order_then_file_order() {
    let (_dir, path) = tmp();
    // Written out of order, in small chunks: 300, 100, 200 (truth), 200 (cloud), 100.
    let msgs = vec![
        (0, 300, json_of(&cloud(3, 300))),
        (0, 100, json_of(&cloud(1, 100))),
        (1, 200, json_of(&truth(2, 200))),
        (0, 200, json_of(&cloud(2, 200))),
        (1, 100, json_of(&truth(1, 100))),
    ];
    write(&path, &std_channels(), &msgs, Some(300));
    let got: Vec<(usize, u64)> = drain(&mut open(&path, &[]).unwrap())
        .into_iter()
        .map(|(p, t, _)| (p, t))
        .collect();
    assert_eq!(got, vec![(0, 100), (1, 100), (1, 200), (0, 200), (0, 300)]);
}

#[test]
fn the_first_channel_of_a_schema_wins_and_a_mapping_picks_another() {
    let (_dir, path) = tmp();
    let channels = vec![
        Ch("source/cloud", "PointCloud", Some(1)),
        Ch("denoise/cloud", "PointCloud", Some(1)),
        Ch("eval/metrics", "Metrics", Some(1)),
    ];
    let msgs = vec![(0, 1, json_of(&cloud(0, 1))), (1, 2, json_of(&cloud(7, 2)))];
    write(&path, &channels, &msgs, None);
    let mut r = open(&path, &[]).unwrap();
    let notes = r.notes.join("\n");
    assert!(
        notes.contains(
            "`denoise/cloud` (PointCloud@v1) not replayed: output `cloud` replays `source/cloud`"
        ),
        "{notes}"
    );
    assert!(
        notes.contains("`eval/metrics` (Metrics@v1) not replayed: no output port sends Metrics"),
        "{notes}"
    );
    assert_eq!(drain(&mut r).len(), 1);

    let mut r = open(&path, &[("cloud", "denoise/cloud")]).unwrap();
    let got = drain(&mut r);
    assert_eq!(got, vec![(0, 2, schemas::encode(&cloud(7, 2)).unwrap())]);
    assert!(
        r.notes
            .join("\n")
            .contains("not replayed (not in config.channels): source/cloud, eval/metrics"),
        "{:?}",
        r.notes
    );
}

#[test]
fn a_mapped_topic_must_exist_and_hold_the_port_schema() {
    let (_dir, path) = tmp();
    write(&path, &std_channels(), &frames(1), None);
    let err = open(&path, &[("cloud", "radar/cloud")]).err().unwrap();
    assert!(
        err.starts_with("config.channels.cloud: topic `radar/cloud` is not in "),
        "{err}"
    );
    assert!(
        err.contains("its topics: `source/cloud` (PointCloud@v1), `source/truth` (GroundTruth@v1)"),
        "{err}"
    );
    let err = open(&path, &[("cloud", "source/truth")]).err().unwrap();
    assert!(
        err.contains(
            "channel `source/truth` holds GroundTruth@v1, but output `cloud` sends PointCloud@v1"
        ),
        "{err}"
    );
}

#[test]
fn unknown_schemas_and_other_versions_are_errors_naming_the_channel() {
    let (_dir, path) = tmp();
    write(
        &path,
        &[
            Ch("source/cloud", "PointCloud", Some(1)),
            Ch("cam/image", "Image", Some(1)),
        ],
        &[],
        None,
    );
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.contains("channel `cam/image` holds schema `Image`, which this build does not know"),
        "{err}"
    );
    assert!(
        err.contains("fix: map the ports to replay with `channels:"),
        "{err}"
    );
    // Mapped away, the foreign channel is only a note.
    let r = open(&path, &[("cloud", "source/cloud")]).unwrap();
    assert!(r.notes.join("").contains("cam/image"));

    write(
        &path,
        &[Ch("source/cloud", "PointCloud", Some(2))],
        &[],
        None,
    );
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.contains(
            "channel `source/cloud` holds PointCloud@v2, but this build's PointCloud is v1"
        ),
        "{err}"
    );
    write(&path, &[Ch("source/cloud", "PointCloud", None)], &[], None);
    let err = open(&path, &[("cloud", "source/cloud")]).err().unwrap();
    assert!(
        err.contains("config.channels.cloud:") && err.contains("has no `runtime.version` metadata"),
        "{err}"
    );

    write(
        &path,
        &[Ch("source/tracks", "Tracks", Some(Tracks::SCHEMA.version))],
        &[],
        None,
    );
    assert!(open(&path, &[]).is_ok(), "tracks have a port");
    write(&path, &[Ch("eval/metrics", "Metrics", Some(1))], &[], None);
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.contains("nothing to replay") && err.contains("`eval/metrics` (Metrics@v1)"),
        "{err}"
    );
}

#[test]
fn missing_empty_and_foreign_files_are_clear_errors() {
    let (dir, path) = tmp();
    let err = open(&path, &[]).err().unwrap();
    assert!(
        err.starts_with("config.path: cannot open ") && err.contains("run.mcap for reading"),
        "{err}"
    );
    let refused = |bytes: &[u8]| {
        std::fs::write(&path, bytes).unwrap();
        open(&path, &[]).err().unwrap()
    };
    assert!(refused(b"").ends_with("run.mcap is empty, not an MCAP file"));
    let err = refused(b"{\"seq\":0,\"points\":[]}\n");
    assert!(
        err.contains("is not an MCAP file") && err.contains("jsonl-source"),
        "{err}"
    );
    assert!(refused(b"\x89MC").contains("is not an MCAP file"));
    // The magic, then garbage: nothing is readable.
    let mut junk = mcap::MAGIC.to_vec();
    junk.extend_from_slice(&[0xff; 100]);
    let err = refused(&junk);
    assert!(err.contains("not a readable MCAP file"), "{err}");
    drop(dir);
}

#[test]
fn a_truncated_file_replays_what_is_readable_with_a_warning() {
    let (_dir, path) = tmp();
    // Small chunks, so that a cut keeps whole chunks before it.
    write(&path, &std_channels(), &frames(40), Some(2000));
    let whole = std::fs::read(&path).unwrap();
    let summary_start = mcap::read::footer(&whole).unwrap().summary_start as usize;

    // Cut inside the summary: every message is there.
    std::fs::write(&path, &whole[..summary_start + 10]).unwrap();
    let mut r = open(&path, &[]).unwrap();
    assert_eq!(r.order, Order::File);
    let warnings = r.take_warnings().join("\n");
    assert!(
        warnings.contains("no valid footer") && warnings.contains("not closed"),
        "{warnings}"
    );
    assert_eq!(drain(&mut r).len(), 80);

    // Cut in the middle: the chunks before the cut.
    std::fs::write(&path, &whole[..whole.len() / 2]).unwrap();
    let mut r = open(&path, &[]).unwrap();
    let warnings = r.take_warnings().join("\n");
    assert!(
        warnings.contains("only the first") && warnings.contains("cut off"),
        "{warnings}"
    );
    let got = drain(&mut r);
    assert!(got.len() > 10 && got.len() < 80, "{}", got.len());
    assert_eq!(got.len() as u64, r.total);
    assert!(
        r.summary().contains("the rest of the file cannot be read"),
        "{}",
        r.summary()
    );
    for (i, (_, t, _)) in got.iter().enumerate() {
        assert_eq!(
            *t,
            (i as u64 / 2) * 100_000_000,
            "file order, nothing lost before the cut"
        );
    }
}

#[test]
fn a_message_that_does_not_decode_is_skipped_with_a_warning() {
    let (_dir, path) = tmp();
    let msgs = vec![
        (0, 1, json_of(&cloud(0, 1))),
        (0, 2, b"{\"header\":{}}".to_vec()),
        (0, 3, vec![0xff, 0xfe]),
        (0, 4, json_of(&cloud(3, 4))),
    ];
    write(&path, &std_channels(), &msgs, None);
    let mut r = open(&path, &[]).unwrap();
    let got = drain(&mut r);
    assert_eq!(got.iter().map(|m| m.1).collect::<Vec<_>>(), vec![1, 4]);
    let warnings = r.take_warnings();
    assert_eq!(warnings.len(), 2);
    assert!(
        warnings[0].contains(
            "channel `source/cloud` message 2 (log time 2 ns): cannot decode message: missing field"
        ),
        "{warnings:?}"
    );
    assert!(
        warnings[1].contains("message 3") && warnings[1].contains("not UTF-8"),
        "{warnings:?}"
    );
    assert!(r.summary().contains("2 skipped"));
}
