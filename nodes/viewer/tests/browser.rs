//! The page in a real (headless) browser: Debian's `chromium` renders a moving human and
//! drone; the DOM must list both tracks and a screenshot is saved for a human to look at.
//!
//! Skipped (with a message) without /usr/bin/chromium, unless RUNTIME_REQUIRE_CHROMIUM=1.
//! The screenshot goes to $VIEWER_SCREENSHOT, else <target dir>/viewer-screenshot.png.

use node_viewer::{Viewer, ViewerConfig};
use runtime_sdk::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

const CHROMIUM: &str = "/usr/bin/chromium";

/// Frame `i` at 20 Hz: a walker crossing at y ≈ 4.5 m, a drone climbing away at x = 1.5 m
/// (their paths never meet, so the icons stay apart in the screenshot).
fn scene(i: u64) -> (Tracks, PointCloud) {
    let t = i as f32 / 20.0;
    let header = Header {
        seq: i,
        stamp_ns: i * 50_000_000,
        frame_id: "radar".into(),
    };
    let walker = [-2.0 + (0.5 * t) % 4.0, 4.5 + 0.2 * (2.0 * t).sin(), 1.0];
    let drone = [1.5, 1.0 + (0.4 * t) % 2.5, 1.8];
    let track = |id, class, state, position: [f32; 3], velocity| Track {
        id,
        class,
        state,
        position,
        velocity,
        position_std: [0.1, 0.1, 0.1],
        age: i as u32,
        hits: i as u32,
    };
    let tracks = vec![
        track(
            1,
            Class::Human,
            TrackState::Confirmed,
            walker,
            [0.5, 0.0, 0.0],
        ),
        track(
            2,
            Class::Drone,
            TrackState::Confirmed,
            drone,
            [0.0, 0.4, 0.0],
        ),
        track(
            3,
            Class::Unknown,
            TrackState::Tentative,
            [-1.5, 6.0, 0.5],
            [0.0; 3],
        ),
    ];
    let around = |c: [f32; 3], k: u64| Point {
        x: c[0] + 0.8 * ((k * 37 + i) % 11) as f32 / 11.0 - 0.4,
        y: c[1] + 0.8 * ((k * 53 + i) % 13) as f32 / 13.0 - 0.4,
        ..Default::default()
    };
    let points = (0..30)
        .map(|k| around(walker, k))
        .chain((0..10).map(|k| around(drone, k)))
        .collect();
    (
        Tracks {
            header: header.clone(),
            tracks,
        },
        PointCloud { header, points },
    )
}

/// Runs chromium headless on `url` with `extra` flags; stdout, or a panic with its stderr.
fn chromium(url: &str, extra: &[&str]) -> String {
    let profile = std::env::temp_dir().join(format!(
        "viewer-chromium-{}-{}",
        std::process::id(),
        extra.len()
    ));
    let mut child = Command::new(CHROMIUM)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
        ])
        .args([
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        // Virtual time stops while a request is open, so the page polls /state (`?poll`)
        // instead of holding an event stream (which the socket tests cover).
        .arg("--virtual-time-budget=3000")
        .args(extra)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("chromium starts");
    // Read stdout on a thread: a full pipe must not stall the browser while we wait.
    let mut stdout = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).ok();
        s
    });
    let deadline = Instant::now() + Duration::from_secs(90);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            child.kill().ok();
            panic!("chromium did not finish within 90 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let out = reader.join().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).ok();
    std::fs::remove_dir_all(&profile).ok();
    assert!(
        status.success(),
        "chromium failed ({status}) on {url}:\n{err}"
    );
    out
}

fn screenshot_path() -> PathBuf {
    if let Some(p) = std::env::var_os("VIEWER_SCREENSHOT") {
        return PathBuf::from(p);
    }
    // The test binary is <target>/<profile>/deps/browser-…: the screenshot goes in <target>.
    let exe = std::env::current_exe().unwrap();
    exe.ancestors()
        .nth(3)
        .unwrap_or(Path::new("."))
        .join("viewer-screenshot.png")
}

#[test]
fn headless_chromium_shows_the_tracks() {
    if !Path::new(CHROMIUM).exists() {
        if std::env::var("RUNTIME_REQUIRE_CHROMIUM").as_deref() == Ok("1") {
            panic!(
                "RUNTIME_REQUIRE_CHROMIUM=1 but {CHROMIUM} is missing (apt-get install chromium)"
            );
        }
        eprintln!(
            "skipping the browser test: {CHROMIUM} not found (Debian: apt-get install chromium)"
        );
        return;
    }
    let mut viewer = Viewer::new(ViewerConfig {
        port: 0,
        ..Default::default()
    })
    .unwrap();
    let url = format!("{}?poll", viewer.url());
    let feed = |v: &Viewer, i| {
        let (tracks, cloud) = scene(i);
        v.push_cloud(&cloud);
        v.push_tracks(&tracks);
    };
    // A second of history first, so the trails are there from the first picture.
    for i in 0..20 {
        feed(&viewer, i);
    }
    let stop = AtomicBool::new(false);
    let (dom, shot) = std::thread::scope(|scope| {
        scope.spawn(|| {
            let mut i = 20;
            while !stop.load(Ordering::Relaxed) {
                feed(&viewer, i);
                i += 1;
                std::thread::sleep(Duration::from_millis(50));
            }
        });
        let dom = chromium(&url, &["--dump-dom"]);
        let shot = screenshot_path();
        std::fs::remove_file(&shot).ok();
        if let Some(dir) = shot.parent() {
            std::fs::create_dir_all(dir).unwrap();
        }
        chromium(
            &url,
            &[
                "--window-size=900,700",
                &format!("--screenshot={}", shot.display()),
            ],
        );
        stop.store(true, Ordering::Relaxed);
        (dom, shot)
    });
    viewer.end();

    let list = dom
        .split(r#"<ul id="tracks">"#)
        .nth(1)
        .and_then(|s| s.split("</ul>").next())
        .expect("the track list");
    for item in [
        r#"data-id="1" data-class="human""#,
        r#"data-id="2" data-class="drone""#,
        r#"data-id="3" data-class="unknown""#,
    ] {
        assert!(list.contains(item), "track list lacks {item}: {list}");
    }
    assert!(list.contains(r#"data-state="tentative""#), "{list}");
    assert!(
        dom.contains(r#"<span id="status" class="live">live</span>"#),
        "status is not live"
    );

    let png =
        std::fs::read(&shot).unwrap_or_else(|e| panic!("no screenshot at {}: {e}", shot.display()));
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
    // A blank 900×700 page compresses to a few kB; the drawn map is tens of kB.
    assert!(png.len() > 20_000, "screenshot is only {} bytes", png.len());
    eprintln!(
        "viewer screenshot: {} ({} bytes)",
        shot.display(),
        png.len()
    );
}
