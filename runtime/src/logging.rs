//! The runtime's log: `tracing` to stderr, filtered by `RUST_LOG` (or `RUNTIME_LOG`, its
//! older name). Every node thread runs in a `node{id=…}` span, and plugins' `tracing`
//! lines come back through [`host_services`] into that span, so a line says which node
//! of the graph wrote it, whatever its kind.
//!
//! Reports (the end-of-run tables, evaluators' tables, `runtime nodes`) are not log lines:
//! they stay plain text on the console.

use runtime_sdk::abi::{self, HostServices, RtStr};
use std::io::IsTerminal;
use std::sync::OnceLock;
use tracing::level_filters::LevelFilter;

/// Without `RUST_LOG`: the runtime's and the nodes' lines from `info` up, other crates'
/// (Zenoh's) errors only.
pub const DEFAULT_FILTER: &str = "error,runtime=info,node=info";

pub fn init() {
    let filter = ["RUST_LOG", "RUNTIME_LOG"]
        .iter()
        .find_map(|var| {
            std::env::var(var)
                .ok()
                .filter(|v| !v.trim().is_empty())
                .map(|v| (var, v))
        })
        .map(|(var, v)| {
            tracing_subscriber::EnvFilter::try_new(&v).unwrap_or_else(|e| {
                eprintln!(
                    "runtime: {var}={v:?} is not a log filter ({e}); using {DEFAULT_FILTER:?}"
                );
                tracing_subscriber::EnvFilter::new(DEFAULT_FILTER)
            })
        })
        .unwrap_or_else(|| tracing_subscriber::EnvFilter::new(DEFAULT_FILTER));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .with_target(false)
        .init();
}

/// The services handed to every plugin of ABI 2 and later (one static per process).
pub fn host_services() -> *const HostServices {
    static SERVICES: OnceLock<HostServices> = OnceLock::new();
    SERVICES.get_or_init(|| HostServices {
        max_level: match LevelFilter::current() {
            LevelFilter::OFF => 0,
            LevelFilter::ERROR => abi::LOG_ERROR,
            LevelFilter::WARN => abi::LOG_WARN,
            LevelFilter::INFO => abi::LOG_INFO,
            LevelFilter::DEBUG => abi::LOG_DEBUG,
            _ => abi::LOG_TRACE,
        },
        log: plugin_log,
    })
}

/// A plugin's line, re-emitted under the target `node` in the caller's span (the node's,
/// when it comes from an entry point call). The plugin's module path is not printed: the
/// span names the node.
unsafe extern "C" fn plugin_log(level: u32, _target: RtStr, msg: RtStr) {
    // Never unwind into the plugin.
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: valid for this call by the ABI's contract.
        let msg = unsafe { msg.as_str() };
        match level {
            abi::LOG_ERROR => tracing::error!(target: "node", "{msg}"),
            abi::LOG_WARN => tracing::warn!(target: "node", "{msg}"),
            abi::LOG_INFO => tracing::info!(target: "node", "{msg}"),
            abi::LOG_DEBUG => tracing::debug!(target: "node", "{msg}"),
            _ => tracing::trace!(target: "node", "{msg}"),
        }
    });
}

/// The span every line of one node runs in: `node{id=…}`. At level ERROR, so that any
/// filter that lets a line through also keeps its span (`RUST_LOG=error,node=info` shows
/// nodes' lines with their ids); `RUST_LOG='error,[node{id=cluster}]=debug'` picks one node.
pub fn node_span(id: &str) -> tracing::Span {
    tracing::error_span!(target: "node", "node", id = %id)
}
