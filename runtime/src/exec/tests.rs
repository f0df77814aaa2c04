use super::links::{Wire, subscribe};
use super::*;
use crate::envelope::{self, Envelope};
use crate::graph::QueuePolicy;
use crate::plugin::PortInfo;

fn port(schema: &str, version: u32) -> PortInfo {
    PortInfo {
        name: "in".into(),
        schema: schema.into(),
        version,
        required: true,
    }
}

fn session() -> zenoh::Session {
    crate::transport::open(&crate::graph::ZenohSpec::default()).unwrap()
}

fn drain(rx: &Receiver<Item>) -> (usize, usize) {
    let (mut data, mut eos) = (0, 0);
    while let Ok(item) = rx.try_recv() {
        match item {
            Item::Data(_) => data += 1,
            Item::EndOfStream => eos += 1,
        }
    }
    (data, eos)
}

/// A subscriber on `key` feeding a bounded queue of `capacity`, as `Wiring::inputs` makes one.
fn wired(
    s: &zenoh::Session,
    key: &str,
    expected: PortInfo,
    policy: QueuePolicy,
    capacity: usize,
) -> (
    zenoh::pubsub::Subscriber<()>,
    Receiver<Item>,
    Arc<NodeStats>,
) {
    let stats = Arc::new(NodeStats::new("n", "k"));
    let (tx, rx) = crossbeam_channel::bounded(capacity);
    let wire = Wire {
        policy,
        what: "test".into(),
        queue: (tx, rx.clone()),
        stats: stats.clone(),
        remote: None,
    };
    (subscribe(s, key, expected, wire).unwrap(), rx, stats)
}

#[test]
fn foreign_messages_of_another_schema_are_rejected_and_counted() {
    let s = session();
    let (_sub, rx, stats) = wired(&s, "t1/a/b", port("PointCloud", 1), QueuePolicy::Block, 16);
    s.put("t1/a/b", envelope::data("PointCloud", 1, b"x"))
        .wait()
        .unwrap();
    s.put("t1/a/b", envelope::data("Tracks", 1, b"x"))
        .wait()
        .unwrap();
    s.put("t1/a/b", envelope::data("PointCloud", 2, b"x"))
        .wait()
        .unwrap();
    s.put("t1/a/b", b"not an envelope".to_vec()).wait().unwrap();
    s.put("t1/a/b", envelope::end_of_stream()).wait().unwrap();
    assert_eq!(drain(&rx), (1, 1));
    assert_eq!(stats.rejected.load(Ordering::Relaxed), 3);
}

#[test]
fn drop_oldest_keeps_the_newest_and_counts_drops() {
    let s = session();
    let (_sub, rx, stats) = wired(&s, "t2/a/b", port("any", 0), QueuePolicy::DropOldest, 2);
    for i in 0..5u8 {
        s.put("t2/a/b", envelope::data("Custom", 1, &[i]))
            .wait()
            .unwrap();
    }
    assert_eq!(stats.drops.load(Ordering::Relaxed), 3);
    let kept: Vec<u8> = rx
        .try_iter()
        .map(|item| match item {
            Item::Data(z) => match envelope::decode(&z.to_bytes()).unwrap() {
                Envelope::Data { payload, .. } => payload[0],
                _ => unreachable!(),
            },
            Item::EndOfStream => 255,
        })
        .collect();
    assert_eq!(kept, vec![3, 4]);
}

#[test]
fn speed_parses() {
    assert_eq!("max".parse::<Speed>().unwrap(), Speed::Max);
    assert_eq!("2x".parse::<Speed>().unwrap(), Speed::Factor(2.0));
    assert!("fast".parse::<Speed>().unwrap_err().contains("fast"));
    assert!("0".parse::<Speed>().is_err());
}

#[test]
fn a_repeated_end_of_stream_ends_an_input_once() {
    // A lingering upstream host repeats its end of stream; the input's queue must hold one,
    // or a full queue nobody reads any more would block Zenoh's callback.
    let s = session();
    let (_sub, rx, _) = wired(&s, "t3/a/b", port("any", 0), QueuePolicy::Block, 8);
    s.put("t3/a/b", envelope::data("Custom", 1, &[1]))
        .wait()
        .unwrap();
    for _ in 0..5 {
        s.put("t3/a/b", envelope::end_of_stream()).wait().unwrap();
    }
    assert_eq!(drain(&rx), (1, 1));
}
