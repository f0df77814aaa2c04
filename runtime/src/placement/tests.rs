use super::*;
use std::sync::{Arc, Mutex};
use std::time::Instant;
use zenoh::Wait;

#[test]
fn a_lingering_process_repeats_its_end_of_stream_until_its_consumer_is_gone() {
    let session = crate::transport::open(&crate::graph::ZenohSpec::default()).unwrap();
    let placement = Placement {
        prefix: "linger/t".into(),
        wiring: "w".into(),
        peers: vec![Peer {
            node: "sink".into(),
            host: "host `b`".into(),
            upstream: false,
        }],
        timeout: Duration::from_secs(10),
        local: ["source".to_string()].into(),
        process: "1-1-me".into(),
        host: "host `a`".into(),
    };
    let presence = Presence::watch(&session, &placement).unwrap();
    let consumer = session
        .liveliness()
        .declare_token("linger/t/sink/w/2-2-other")
        .wait()
        .unwrap();
    let got = Arc::new(Mutex::new(0usize));
    let g = got.clone();
    let _sub = session
        .declare_subscriber("linger/t/source/out")
        .callback(move |s: zenoh::sample::Sample| {
            if let Ok(crate::envelope::Envelope::EndOfStream) =
                crate::envelope::decode(&s.payload().to_bytes())
            {
                *g.lock().unwrap() += 1;
            }
        })
        .wait()
        .unwrap();
    let started = Instant::now();
    std::thread::scope(|scope| {
        scope.spawn(|| presence.linger(&placement, &session, &["linger/t/source/out".into()]));
        while *got.lock().unwrap() < 2 {
            assert!(started.elapsed() < Duration::from_secs(5), "no repeats");
            std::thread::sleep(Duration::from_millis(10));
        }
        consumer.undeclare().wait().unwrap();
    });
    // It left once the consumer's token went, long before the 10 s timeout.
    assert!(started.elapsed() < Duration::from_secs(6));
    assert!(*got.lock().unwrap() >= 2);
}
