//! The one Zenoh session of a runtime process, opened from a graph's `zenoh:` section.

use crate::graph::ZenohSpec;
use zenoh::Wait;

fn json(v: impl serde::Serialize) -> String {
    serde_json::to_string(&v).expect("plain values serialise")
}

/// Build the Zenoh config: peer mode, multicast scouting off unless asked for, explicit endpoints.
pub fn config(spec: &ZenohSpec) -> Result<zenoh::Config, String> {
    let mut c = match &spec.config {
        Some(file) => zenoh::Config::from_file(file)
            .map_err(|e| format!("zenoh.config: cannot load {}: {e}", file.display()))?,
        None => zenoh::Config::default(),
    };
    let mode = spec.mode.as_deref().unwrap_or("peer");
    if !matches!(mode, "peer" | "client" | "router") {
        return Err(format!(
            "zenoh.mode: `{mode}` is not one of peer, client, router"
        ));
    }
    let set = |c: &mut zenoh::Config, key: &str, value: String| {
        c.insert_json5(key, &value)
            .map_err(|e| format!("zenoh: cannot set {key} = {value}: {e}"))
    };
    // A config file's own mode stands unless `zenoh.mode` is given.
    if spec.config.is_none() || spec.mode.is_some() {
        set(&mut c, "mode", json(mode))?;
    }
    if spec.config.is_none() || !spec.listen.is_empty() {
        set(&mut c, "listen/endpoints", json(&spec.listen))?;
    }
    if spec.config.is_none() || !spec.connect.is_empty() {
        set(&mut c, "connect/endpoints", json(&spec.connect))?;
    }
    set(
        &mut c,
        "scouting/multicast/enabled",
        json(spec.multicast_scouting),
    )?;
    Ok(c)
}

pub fn open(spec: &ZenohSpec) -> Result<zenoh::Session, String> {
    let c = config(spec)?;
    zenoh::open(c).wait().map_err(|e| {
        let hint = if spec.listen.is_empty() {
            "is a router or peer running there, and (TLS) does it accept this process's certificate, and this process its CA?".to_string()
        } else {
            "is another run already listening on that endpoint? change `zenoh.listen` or use --set zenoh.listen=[]".to_string()
        };
        let config = spec.config.as_ref().map(|f| format!(", config {}", f.display())).unwrap_or_default();
        format!("cannot open the Zenoh session (listen {:?}, connect {:?}{config}): {e}; {hint}", spec.listen, spec.connect)
    })
}

/// A link publisher: `Block` congestion control (a full link holds the sender back instead
/// of dropping, Zenoh's default) and express (no batching: latency over throughput).
pub fn publisher(
    session: &zenoh::Session,
    key: &str,
) -> Result<zenoh::pubsub::Publisher<'static>, String> {
    session
        .declare_publisher(key.to_string())
        .congestion_control(zenoh::qos::CongestionControl::Block)
        .express(true)
        .wait()
        .map_err(|e| format!("cannot publish on `{key}`: {e}"))
}
