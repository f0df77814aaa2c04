//! A network link cut between two network namespaces (needs root; skipped, said on
//! stderr, without).

use super::*;

/// Two network namespaces joined by a veth pair, made with `ip netns` (needs root);
/// removed on drop.
struct Netns {
    a: String,
    b: String,
    veth_a: String,
}

impl Netns {
    fn ip(args: &[&str]) -> Result<(), String> {
        let o = Command::new("ip")
            .args(args)
            .output()
            .map_err(|e| format!("ip: {e}"))?;
        if o.status.success() {
            Ok(())
        } else {
            Err(format!(
                "ip {}: {}",
                args.join(" "),
                String::from_utf8_lossy(&o.stderr).trim()
            ))
        }
    }

    /// Namespaces `a` (10.77.<n>.1) and `b` (10.77.<n>.2), or why they cannot be made.
    fn make() -> Result<Netns, String> {
        let id = std::process::id() % 100_000;
        let n = Netns {
            a: format!("rtA{id}"),
            b: format!("rtB{id}"),
            veth_a: format!("vA{id}"),
        };
        let veth_b = format!("vB{id}");
        let net = id % 250;
        let (addr_a, addr_b) = (format!("10.77.{net}.1/24"), format!("10.77.{net}.2/24"));
        Netns::ip(&["netns", "add", &n.a])?;
        Netns::ip(&["netns", "add", &n.b])?;
        Netns::ip(&[
            "link", "add", &n.veth_a, "type", "veth", "peer", "name", &veth_b,
        ])?;
        Netns::ip(&["link", "set", &n.veth_a, "netns", &n.a])?;
        Netns::ip(&["link", "set", &veth_b, "netns", &n.b])?;
        Netns::ip(&["-n", &n.a, "addr", "add", &addr_a, "dev", &n.veth_a])?;
        Netns::ip(&["-n", &n.b, "addr", "add", &addr_b, "dev", &veth_b])?;
        for (ns, dev) in [(&n.a, &n.veth_a), (&n.b, &veth_b)] {
            Netns::ip(&["-n", ns, "link", "set", dev, "up"])?;
            Netns::ip(&["-n", ns, "link", "set", "lo", "up"])?;
        }
        Ok(n)
    }

    fn addr(&self, side: u8) -> String {
        format!("10.77.{}.{side}", (std::process::id() % 100_000) % 250)
    }

    /// `runtime …` inside namespace `ns`.
    fn runtime_in(ns: &str, args: &[String]) -> Command {
        let plain = runtime();
        let mut cmd = Command::new("ip");
        cmd.args(["netns", "exec", ns])
            .arg(plain.get_program())
            .args(args);
        cmd.env("RUNTIME_NO_BUILD", "1")
            .env_remove("RUNTIME_PLUGIN_PATH")
            .current_dir(root());
        cmd
    }

    fn link(&self, up: bool) {
        Netns::ip(&[
            "-n",
            &self.a,
            "link",
            "set",
            &self.veth_a,
            if up { "up" } else { "down" },
        ])
        .unwrap();
    }
}

impl Drop for Netns {
    fn drop(&mut self) {
        let _ = Netns::ip(&["netns", "del", &self.a]);
        let _ = Netns::ip(&["netns", "del", &self.b]);
    }
}

#[test]
fn a_cut_network_link_between_namespaces_is_survived_and_its_lost_frames_counted() {
    let ns = match Netns::make() {
        Ok(ns) => ns,
        Err(why) => {
            eprintln!("skipped: network namespaces are not available here ({why})");
            return;
        }
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tracks.jsonl");
    // A 1 s Zenoh lease (default 10 s) so that a 3 s cut closes the links.
    let lease = dir.path().join("lease.json5");
    std::fs::write(
        &lease,
        "{ transport: { link: { tx: { lease: 1000, keep_alive: 4 } } } }",
    )
    .unwrap();
    let (a, b) = (ns.addr(1), ns.addr(2));
    const FRAMES: usize = 1000;
    let args = |h: &str| -> Vec<String> {
        let mut v: Vec<String> = [
            "run",
            GRAPH,
            "--speed",
            "5",
            "--host",
            h,
            "--wait-timeout",
            "20",
        ]
        .map(String::from)
        .to_vec();
        for kv in [
            format!("hosts.edge.listen=[tcp/{a}:7451]"),
            format!("hosts.compute.listen=[tcp/{b}:7452]"),
            format!("hosts.compute.connect=[tcp/{a}:7451]"),
            format!("hosts.viewer.listen=[tcp/{b}:7453]"),
            format!("hosts.viewer.connect=[tcp/{a}:7451, tcp/{b}:7452]"),
            format!("zenoh.config={}", lease.display()),
            "nodes.viewer.config.port=0".into(),
            format!("nodes.source.config.frames={FRAMES}"),
            format!("nodes.log.config.path={}", out.display()),
        ] {
            v.push("--set".into());
            v.push(kv);
        }
        v
    };
    // edge alone in namespace a; compute and viewer in b, across the veth link.
    let viewer = spawn(&mut Netns::runtime_in(&ns.b, &args("viewer")));
    let compute = spawn(&mut Netns::runtime_in(&ns.b, &args("compute")));
    let edge = spawn(&mut Netns::runtime_in(&ns.a, &args("edge")));
    wait_for_lines(&out, 60, 30);
    ns.link(false);
    std::thread::sleep(Duration::from_secs(3));
    ns.link(true);
    let e = ok("edge", edge);
    let c = ok("compute", compute);
    let v = ok("viewer", viewer);
    let row = all(&e)
        .lines()
        .find(|l| l.starts_with("source "))
        .map(str::to_string)
        .unwrap_or_default();
    assert_eq!(
        row.split_whitespace().nth(3),
        Some(&*(2 * FRAMES).to_string()),
        "the source kept going: {row}"
    );
    let (c, text) = (all(&c), all(&v));
    assert!(
        c.contains("upstream `denoise` on host `edge` is gone") && c.contains("is back"),
        "{c}"
    );
    // A 3 s cut, then links that come back one after the other: within 6 s = 600 frames.
    let lost = one_outage(&seqs(&read_jsonl(&out)), FRAMES as u64, 600);
    assert_eq!(missing(&text, "log", "in"), Some(lost), "{text}");
    eprintln!("3 s cut of the veth link: {lost} frames lost of {FRAMES}, counted");
}
