use crate::csv::{HEADER, TrackCsvConfig, TrackCsvWriter};
use runtime_sdk::schemas::{Class, Header, Track, TrackState, Tracks};

fn sample() -> Tracks {
    let track = Track {
        id: 7,
        class: Class::Drone,
        state: TrackState::Coasting,
        position: [1.5, 4.25, 2.0],
        velocity: [-0.5, 0.0, 0.125],
        position_std: [0.1, 0.2, 0.3],
        age: 12,
        hits: 9,
    };
    Tracks {
        header: Header {
            seq: 3,
            stamp_ns: 150_000_000,
            frame_id: "radar".into(),
        },
        tracks: vec![track],
    }
}

#[test]
fn rows_follow_the_header() {
    let mut w = TrackCsvWriter::new(Vec::new(), "mem".into()).unwrap();
    w.write(&sample()).unwrap();
    w.write(&Tracks::default()).unwrap(); // an empty frame writes nothing
    assert_eq!(w.rows, 1);
    let text = String::from_utf8(w.into_inner()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], HEADER);
    assert_eq!(
        lines[1],
        "3,150000000,7,drone,coasting,1.5,4.25,2,-0.5,0,0.125,0.1,0.2,12,9"
    );
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0].split(',').count(), lines[1].split(',').count());
}

#[test]
fn file_is_created_with_its_folders_and_flushed_on_close() {
    let dir = std::env::temp_dir().join(format!("track-csv-test-{}", std::process::id()));
    let path = dir.join("a/b/tracks.csv");
    let mut w = TrackCsvWriter::create(&TrackCsvConfig { path: path.clone() }).unwrap();
    w.write(&sample()).unwrap();
    w.close().unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().count(), 2);
    // A file where a folder is needed: the error names the path.
    let blocked = path.join("x.csv");
    let err = TrackCsvWriter::create(&TrackCsvConfig { path: blocked })
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("config.path") && err.contains("tracks.csv"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
