//! On loopback only: every socket here is bound to 127.0.0.1, port 0 (a free one), and
//! every datagram goes to 127.0.0.1.

use super::*;
use crate::net::udp_in_ethernet;
use crate::pcap_source::PcapScans;
use crate::pcap_source::build::{frame, records, shared_capture};
use crate::vlp16::MODE_STRONGEST;
use crate::vlp16::build::{azimuths, packet};
use std::net::Ipv4Addr;
use std::thread;

const LOOPBACK: IpAddr = IpAddr::V4(Ipv4Addr::LOCALHOST);
const NS_PER_HOUR: u64 = 3_600_000_000_000;

fn bind(options: UdpOptions) -> UdpScans {
    UdpScans::bind(LOOPBACK, 0, ScanOptions::default(), options).unwrap()
}

/// Sends `payloads` to `to` from a loopback socket, `gap` apart, in a thread.
fn send(to: SocketAddr, payloads: Vec<Vec<u8>>, gap: Duration) -> thread::JoinHandle<SocketAddr> {
    assert!(to.ip().is_loopback());
    let socket = UdpSocket::bind((LOOPBACK, 0)).unwrap();
    thread::spawn(move || {
        for p in &payloads {
            socket.send_to(p, to).unwrap();
            thread::sleep(gap);
        }
        socket.local_addr().unwrap()
    })
}

/// Receives until the stream ends (`timeout` must be set); the scans and warnings, and
/// the longest a `receive` took.
fn run(source: &mut UdpScans) -> (Vec<Scan>, Vec<String>, Duration) {
    assert!(source.options.timeout.is_some());
    let (mut scans, mut warnings, mut longest) = (Vec::new(), Vec::new(), Duration::ZERO);
    loop {
        let t0 = Instant::now();
        let live = source.receive().unwrap();
        longest = longest.max(t0.elapsed());
        warnings.extend(source.take_warnings());
        scans.extend(std::iter::from_fn(|| source.next_ready()));
        if !live {
            return (scans, warnings, longest);
        }
    }
}

#[test]
fn the_shared_capture_sent_to_loopback_gives_the_clouds_of_the_file() {
    let Some((path, bytes)) = shared_capture() else {
        return;
    };
    let mut file = PcapScans::new(&bytes[..], "file", ScanOptions::default()).unwrap();
    let expected: Vec<Scan> = std::iter::from_fn(|| file.next_scan().unwrap()).collect();
    // Every UDP payload, position packets too (they are the wrong size on this port).
    let payloads: Vec<Vec<u8>> = records(&bytes)
        .iter()
        .map(|r| udp_in_ethernet(&frame(&bytes, r)).unwrap().payload.to_vec())
        .collect();
    assert_eq!(payloads.len(), 100);

    let options = UdpOptions::from_seconds(0.3, 1.0);
    let mut source = bind(options);
    let sender = send(source.address(), payloads, Duration::from_millis(1));
    let (scans, warnings, longest) = run(&mut source);
    let from = sender.join().unwrap();
    println!("{}: {}", path.display(), source.summary("-"));

    assert_eq!(scans.len(), expected.len());
    for (udp, pcap) in scans.iter().zip(&expected) {
        assert_eq!(udp.points, pcap.points);
        assert_eq!((udp.firings, udp.complete), (pcap.firings, pcap.complete));
        // The same sensor clock, placed by the receive time instead of the capture's.
        let offset = udp.stamp_ns.abs_diff(pcap.stamp_ns);
        assert_eq!(offset % NS_PER_HOUR, 0, "stamps differ by whole hours only");
    }
    let stats = source.stats();
    assert_eq!(
        (stats.records, stats.data_packets, stats.missing_packets),
        (100, 84, 0)
    );
    assert_eq!(
        stats
            .skipped
            .get("packets of the wrong size (not 1206 bytes)"),
        16
    );
    let addr = source.address();
    assert_eq!(warnings[0], format!("first packet on {addr} from {from}"));
    assert!(warnings.iter().any(|w| w.contains("product byte 0x21")));
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with(&format!("no packet on {addr} for 0.3 s")))
    );
    assert!(
        longest < Duration::from_millis(300),
        "a receive took {longest:?}"
    );
    assert!(
        source
            .summary("-")
            .ends_with("; 1 silences warned about; ended: no packet for 1 s (config.timeout_s)"),
        "{}",
        source.summary("-")
    );
}

#[test]
fn without_packets_receive_returns_in_bounded_time_and_warns_once_then_times_out() {
    let mut source = bind(UdpOptions::from_seconds(0.3, 1.0));
    let t0 = Instant::now();
    let (scans, warnings, longest) = run(&mut source);
    let took = t0.elapsed();
    assert!(scans.is_empty());
    assert!(
        longest < Duration::from_millis(300),
        "a receive took {longest:?}"
    );
    assert!(
        (Duration::from_secs(1)..Duration::from_millis(2500)).contains(&took),
        "{took:?}"
    );
    assert_eq!(
        warnings,
        [format!(
            "no packet on {} for 0.3 s — is the sensor connected and sending to this host's address? \
             (check its web page's destination IP and port)",
            source.address()
        )]
    );
    assert_eq!(source.silences(), 1);
    assert!(!source.receive().unwrap(), "ended stays ended");
    // At least the OS default (208 KiB); 4 MiB asked for, capped by net.core.rmem_max.
    println!("receive buffer: {:?} bytes", source.receive_buffer());
    assert!(source.receive_buffer().unwrap() >= 200_000);
}

#[test]
fn packets_after_a_silence_are_announced_and_a_second_sender_is_skipped() {
    let mut source = bind(UdpOptions::from_seconds(0.2, 0.0));
    let mut warnings = Vec::new();
    while source.silences() == 0 {
        assert!(source.receive().unwrap(), "no timeout: live");
        warnings.extend(source.take_warnings());
    }
    let data = packet(azimuths(0, 40), MODE_STRONGEST, 0);
    let from = send(source.address(), vec![data.clone()], Duration::ZERO)
        .join()
        .unwrap();
    let other = send(source.address(), vec![data], Duration::ZERO)
        .join()
        .unwrap();
    while source.stats().records < 2 {
        source.receive().unwrap();
    }
    warnings.extend(source.take_warnings());
    let addr = source.address();
    assert!(
        warnings[1].starts_with(&format!(
            "packets arriving again on {addr} from {from}, after 0."
        )),
        "{warnings:?}"
    );
    assert_eq!(
        warnings[2],
        format!(
            "{addr}: packets from {other} skipped: this source reads one sensor, {from} (the first to send); \
             give each sensor its own port on its web page (shown once)"
        )
    );
    assert_eq!(source.stats().data_packets, 1);
    source.finish();
    assert_eq!(
        source.next_ready().map(|s| s.firings),
        Some(384),
        "the scan in progress, at the end"
    );
}

#[test]
fn a_port_in_use_or_an_address_not_of_this_host_is_an_error_naming_it() {
    let taken = UdpSocket::bind((LOOPBACK, 0)).unwrap();
    let port = taken.local_addr().unwrap().port();
    let err = UdpScans::bind(
        LOOPBACK,
        port,
        ScanOptions::default(),
        UdpOptions::default(),
    )
    .err()
    .unwrap();
    assert!(
        err.starts_with(&format!(
            "config.port: cannot receive on 127.0.0.1:{port}: the port is in use by another program \
             (another runtime, a Velodyne driver, VeloView?); stop it, or set config.port / config.bind ("
        )),
        "{err}"
    );
    // TEST-NET-1 is no address of this host: binding fails, nothing is sent.
    let ip: IpAddr = "192.0.2.1".parse().unwrap();
    let err = UdpScans::bind(ip, 0, ScanOptions::default(), UdpOptions::default())
        .err()
        .unwrap();
    assert!(
        err.starts_with(
            "config.bind: cannot receive on 192.0.2.1:0: 192.0.2.1 is not an address of this host"
        ),
        "{err}"
    );
}

#[test]
fn a_malformed_datagram_is_skipped_and_told_once_but_a_wrong_return_mode_is_an_error() {
    let mut source = bind(UdpOptions::from_seconds(0.0, 0.0));
    let mut bad = packet(azimuths(0, 40), MODE_STRONGEST, 0);
    bad[0] = 0;
    send(source.address(), vec![bad.clone(), bad], Duration::ZERO)
        .join()
        .unwrap();
    while source.stats().records < 2 {
        source.receive().unwrap();
    }
    let warnings = source.take_warnings();
    assert_eq!(source.stats().skipped.get("malformed data packets"), 2);
    assert!(
        warnings[1].ends_with(
            "skipped: block 0 (payload byte 0) starts 00 EE, not the block flag FF EE (shown once; all are counted)"
        ),
        "{warnings:?}"
    );

    let dual = ScanOptions {
        return_mode: crate::config::ReturnMode::Dual,
        ..ScanOptions::default()
    };
    let mut source = UdpScans::bind(LOOPBACK, 0, dual, UdpOptions::default()).unwrap();
    let good = packet(azimuths(0, 40), MODE_STRONGEST, 0);
    send(source.address(), vec![good], Duration::ZERO)
        .join()
        .unwrap();
    let err = loop {
        match source.receive() {
            Ok(_) => continue,
            Err(e) => break e,
        }
    };
    assert!(
        err.ends_with("the packet is strongest (0x37) but config.return_mode is `dual`; set `any` or the capture's mode"),
        "{err}"
    );
}
