//! `runtime nodes`, `graph`, `echo` and `hz`.

use crate::envelope::{self, Envelope};
use crate::graph::ZenohSpec;
use crate::plugin::{Kind, Registry, search_dirs};
use std::process::ExitCode;
use std::time::{Duration, Instant};
use zenoh::Wait;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::Subscriber;
use zenoh::sample::Sample;

mod draw;
pub use draw::{dot, mermaid};

fn ports(ports: &[crate::plugin::PortInfo]) -> String {
    if ports.is_empty() {
        return "-".into();
    }
    ports
        .iter()
        .map(|p| {
            format!(
                "{}: {}{}",
                p.name,
                p.schema_id(),
                if p.required { "" } else { " (optional)" }
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn describe(kind: &Kind) -> String {
    let mut out = format!("{}  —  {}\n", kind.name, kind.description);
    out += &format!(
        "  library: {} (sdk {})\n",
        kind.file.display(),
        kind.sdk_version
    );
    out += &format!("  inputs:  {}\n", ports(&kind.inputs));
    out += &format!("  outputs: {}\n", ports(&kind.outputs));
    match &kind.config_defaults {
        serde_json::Value::Object(m) if !m.is_empty() => {
            out += "  config:\n";
            for (key, default) in m {
                let doc = kind
                    .config_docs
                    .get(key)
                    .and_then(|d| d.as_str())
                    .unwrap_or("");
                out += &format!("    {key:<18} = {:<14} {doc}\n", default.to_string());
            }
        }
        _ => out += "  config:  (none)\n",
    }
    out
}

pub fn list_nodes(only: Option<&str>) -> Result<ExitCode, String> {
    let reg = Registry::scan(search_dirs());
    let dirs: Vec<String> = reg.dirs.iter().map(|d| d.display().to_string()).collect();
    if let Some(name) = only {
        let kind = reg.kinds.get(name).ok_or_else(|| {
            format!(
                "unknown node kind `{name}`; known: {}",
                reg.kinds.keys().cloned().collect::<Vec<_>>().join(", ")
            )
        })?;
        print!("{}", describe(kind));
        return Ok(ExitCode::SUCCESS);
    }
    println!("plugin search path: {}", dirs.join(":"));
    if reg.kinds.is_empty() {
        println!("no node kinds found (build the node crates, or set RUNTIME_PLUGIN_PATH)");
    }
    for kind in reg.kinds.values() {
        println!();
        print!("{}", describe(kind));
    }
    for p in &reg.problems {
        tracing::warn!("{p}");
    }
    Ok(ExitCode::SUCCESS)
}

/// Where a tap (`echo`, `hz`, `put`) connects, and an optional Zenoh config file (TLS
/// certificates, credentials) whose own endpoints the `--connect` flags replace.
#[derive(clap::Args, Clone, Debug)]
pub struct TapArgs {
    /// Endpoint of a running graph's Zenoh listener (or a router).
    #[arg(long, default_value = "tcp/127.0.0.1:7447")]
    pub connect: Vec<String>,
    /// A Zenoh config file (JSON5), e.g. deploy/tls/client.json5 for a TLS network.
    #[arg(long)]
    pub zenoh_config: Option<std::path::PathBuf>,
}

fn tap_session(tap: TapArgs) -> Result<zenoh::Session, String> {
    let connect = tap.connect;
    let session = crate::transport::open(&ZenohSpec {
        connect: connect.clone(),
        config: tap.zenoh_config,
        ..ZenohSpec::default()
    })?;
    if session.info().peers_zid().wait().next().is_none()
        && session.info().routers_zid().wait().next().is_none()
    {
        tracing::info!(
            "nothing reachable at {} yet; waiting (a graph is tappable when its `zenoh.listen` has an endpoint; pass it with --connect)",
            connect.join(", ")
        );
    }
    Ok(session)
}

/// Shorten long arrays for a readable terminal line.
fn elide(v: &mut serde_json::Value, keep: usize) {
    match v {
        serde_json::Value::Array(items) => {
            let n = items.len();
            if n > keep {
                items.truncate(keep);
                items.push(serde_json::Value::String(format!("… {} more", n - keep)));
            }
            items.iter_mut().for_each(|i| elide(i, keep));
        }
        serde_json::Value::Object(m) => m.values_mut().for_each(|i| elide(i, keep)),
        _ => {}
    }
}

/// Keys used to be `<graph>/<node>/<port>`: point a three-segment key at the default instance.
fn hint_instance(key: &str) {
    let parts: Vec<&str> = key.split('/').collect();
    if parts.len() == 3 && !key.contains('*') {
        tracing::info!(
            "link keys are <graph>/<instance>/<node>/<port>; did you mean `{}/{}/{}/{}` (or `{}/*/{}/{}` for every instance)?",
            parts[0],
            crate::graph::DEFAULT_INSTANCE,
            parts[1],
            parts[2],
            parts[0],
            parts[1],
            parts[2]
        );
    }
}

/// `echo`'s and `hz`'s subscription to `key`, told as "`doing` `key`". The session comes
/// along: the subscription lasts only as long as it.
fn tap_subscribe(
    key: &str,
    tap: TapArgs,
    doing: &str,
) -> Result<(zenoh::Session, Subscriber<FifoChannelHandler<Sample>>), String> {
    hint_instance(key);
    let session = tap_session(tap)?;
    let sub = session
        .declare_subscriber(key.to_string())
        .wait()
        .map_err(|e| format!("cannot subscribe to `{key}`: {e}"))?;
    tracing::info!("{doing} `{key}` (Ctrl-C to stop)");
    Ok((session, sub))
}

pub fn echo(key: &str, tap: TapArgs, count: Option<u64>, full: bool) -> Result<ExitCode, String> {
    let (_session, sub) = tap_subscribe(key, tap, "listening on")?;
    let mut seen = 0;
    while let Ok(sample) = sub.recv() {
        let bytes = sample.payload().to_bytes();
        let line = match envelope::decode(&bytes) {
            Ok(Envelope::EndOfStream) => "end of stream".to_string(),
            Ok(Envelope::Data {
                schema,
                version,
                payload,
                ..
            }) => match schemas::to_json(schema, version, payload) {
                Ok(mut json) => {
                    if !full {
                        elide(&mut json, 4);
                    }
                    format!("{schema} {json}")
                }
                Err(e) => format!(
                    "{schema}@v{version}: {} bytes, not decodable here: {e}",
                    payload.len()
                ),
            },
            Err(e) => format!("{} bytes: {e}", bytes.len()),
        };
        println!("{} {line}", sample.key_expr());
        seen += 1;
        if count.is_some_and(|c| seen >= c) {
            break;
        }
    }
    Ok(ExitCode::SUCCESS)
}

pub fn hz(key: &str, tap: TapArgs, duration: Option<f64>) -> Result<ExitCode, String> {
    let (_session, sub) = tap_subscribe(key, tap, "measuring the rate of")?;
    let start = Instant::now();
    let end = duration.map(|d| start + Duration::from_secs_f64(d));
    let mut window_start = Instant::now();
    let (mut in_window, mut total, mut bytes) = (0u64, 0u64, 0u64);
    loop {
        let now = Instant::now();
        if end.is_some_and(|e| now >= e) {
            break;
        }
        let tick = window_start + Duration::from_secs(1);
        let wait = end
            .map_or(tick, |e| e.min(tick))
            .saturating_duration_since(now);
        match sub.recv_timeout(wait) {
            Ok(Some(sample)) => {
                in_window += 1;
                total += 1;
                bytes += sample.payload().len() as u64;
            }
            Ok(None) => {}
            Err(e) => return Err(format!("subscription ended: {e}")),
        }
        let elapsed = window_start.elapsed();
        if elapsed >= Duration::from_secs(1) {
            println!(
                "{key}: {:.2} msg/s ({:.1} kB/s)",
                in_window as f64 / elapsed.as_secs_f64(),
                bytes as f64 / 1e3 / elapsed.as_secs_f64()
            );
            window_start = Instant::now();
            in_window = 0;
            bytes = 0;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{key}: {total} messages in {secs:.1} s, mean {:.2} msg/s",
        total as f64 / secs
    );
    Ok(ExitCode::SUCCESS)
}

/// What `runtime put` sends.
pub enum PutWhat {
    /// A message given as JSON (the form `runtime echo --full` prints), with its envelope.
    Json { schema: String, json: String },
    /// These bytes as the payload of an envelope naming `schema`, unchecked.
    Payload { schema: String, bytes: Vec<u8> },
    /// These bytes as they are, no envelope: what a foreign publisher might send.
    Raw(Vec<u8>),
}

impl PutWhat {
    /// From `put`'s --schema, --json, --payload and --raw.
    pub fn from_args(
        schema: Option<String>,
        json: Option<String>,
        payload: Option<String>,
        raw: Option<String>,
    ) -> Result<PutWhat, String> {
        match (schema, json, payload, raw) {
            (_, _, _, Some(raw)) => Ok(PutWhat::Raw(raw.into_bytes())),
            (Some(schema), Some(json), None, None) => Ok(PutWhat::Json { schema, json }),
            (Some(schema), None, Some(p), None) => Ok(PutWhat::Payload {
                schema,
                bytes: p.into_bytes(),
            }),
            _ => Err(
                "put: give --schema S with --json '{…}' or --payload TEXT, or --raw TEXT".into(),
            ),
        }
    }
}

/// `runtime put`: publish on a key, to inject a test message or to check that receivers
/// (and access control) refuse what they should. Waits (up to `wait`) for a subscriber.
pub fn put(
    key: &str,
    tap: TapArgs,
    what: PutWhat,
    count: u64,
    rate_hz: f64,
    wait: f64,
) -> Result<ExitCode, String> {
    hint_instance(key);
    let bytes = match what {
        PutWhat::Json { schema, json } => {
            let version = schemas::find(&schema)
                .ok_or_else(|| {
                    format!(
                        "put: unknown schema `{schema}` (known: {})",
                        known_schemas()
                    )
                })?
                .version;
            let payload = schemas::from_json_text(&schema, version, &json)
                .map_err(|e| format!("put: --json is not a {schema}: {e}"))?;
            envelope::data(&schema, version, &payload)
        }
        PutWhat::Payload { schema, bytes } => {
            let version = schemas::find(&schema).map_or(1, |s| s.version);
            envelope::data(&schema, version, &bytes)
        }
        PutWhat::Raw(bytes) => bytes,
    };
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(format!("put: --rate-hz {rate_hz}: must be > 0"));
    }
    let session = tap_session(tap)?;
    let publisher = session
        .declare_publisher(key.to_string())
        .wait()
        .map_err(|e| format!("cannot publish on `{key}`: {e}"))?;
    let deadline = Instant::now() + Duration::from_secs_f64(wait.max(0.0));
    let matched = loop {
        let matching = publisher
            .matching_status()
            .wait()
            .map(|m| m.matching())
            .unwrap_or(false);
        if matching || Instant::now() >= deadline {
            break matching;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    if !matched {
        tracing::info!("put: no subscriber of `{key}` reachable after {wait:.1} s; sending anyway");
    }
    let period = Duration::from_secs_f64(1.0 / rate_hz);
    for i in 0..count {
        if i > 0 {
            std::thread::sleep(period);
        }
        publisher
            .put(bytes.clone())
            .wait()
            .map_err(|e| format!("put on `{key}` failed: {e}"))?;
    }
    tracing::info!("put {count} message(s) of {} bytes on `{key}`", bytes.len());
    // Let the last message leave before the session closes.
    std::thread::sleep(Duration::from_millis(200));
    let _ = session.close().wait();
    Ok(if matched {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(3)
    })
}

fn known_schemas() -> String {
    schemas::ALL
        .iter()
        .map(|s| s.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// `runtime router`: Zenoh's own router mode, so that the processes of a distributed graph
/// each connect to one well-known endpoint instead of to every other host.
pub fn router(
    listen: Vec<String>,
    connect: Vec<String>,
    config: Option<std::path::PathBuf>,
) -> Result<ExitCode, String> {
    let spec = ZenohSpec {
        mode: Some("router".into()),
        listen: listen.clone(),
        connect,
        config,
        ..ZenohSpec::default()
    };
    let session = crate::transport::open(&spec)?;
    let (tx, rx) = std::sync::mpsc::channel();
    ctrlc::set_handler(move || {
        let _ = tx.send(());
    })
    .map_err(|e| format!("cannot install the Ctrl-C handler: {e}"))?;
    tracing::info!(
        "Zenoh router {} listening on {} (Ctrl-C to stop)",
        session.zid(),
        listen.join(", ")
    );
    let _ = rx.recv();
    let _ = session.close().wait();
    tracing::info!("router stopped");
    Ok(ExitCode::SUCCESS)
}
