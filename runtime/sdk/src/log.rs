//! A node's log lines go to the runtime: nodes write `tracing::warn!(…)` (re-exported as
//! [`crate::tracing`]), and this subscriber, installed when the host hands over its
//! [`HostServices`], forwards each event across the ABI. The host prints it in the span
//! of the node whose call logged it, filtered by `RUST_LOG` like its own lines.
//!
//! A library has its own copy of `tracing`'s global dispatcher (statics are per shared
//! object), so without this a node's events would go nowhere.

use crate::abi::{self, HostServices, RtStr};
use std::fmt::Write as _;
use std::sync::OnceLock;
use tracing::field::{Field, Visit};
use tracing::span::{Attributes, Id, Record};
use tracing::{Event, Level, Metadata, Subscriber, level_filters::LevelFilter};

static HOST: OnceLock<Host> = OnceLock::new();

/// The node crate this library was built from (`export_nodes!` says it): its own events
/// and the SDK's go to the host up to the host's level, its dependencies' (a web server's
/// connection chatter, say) only from `warn` up.
static OWN_CRATE: OnceLock<&'static str> = OnceLock::new();

/// Called by [`crate::export_nodes!`]'s entry point with the crate's name.
#[doc(hidden)]
pub fn own_crate(name: &'static str) {
    let _ = OWN_CRATE.set(name);
}

/// Whether `target` (a module path) is this node crate's or the SDK's; without a name
/// (a library whose entry was written by hand) everything is.
fn is_own(target: &str) -> bool {
    let Some(own) = OWN_CRATE.get() else {
        return true;
    };
    let first = target.split("::").next().unwrap_or(target);
    first == *own || first == "runtime_sdk"
}

#[derive(Clone, Copy)]
struct Host {
    max_level: u32,
    log: unsafe extern "C" fn(u32, RtStr, RtStr),
}

/// The declaration's `set_host`: keeps the host's services and routes this library's
/// `tracing` events to them. Later calls (a second host in one process) are ignored.
///
/// # Safety
///
/// `host` is null or points at a [`HostServices`] valid for the rest of the process.
pub unsafe extern "C" fn set_host(host: *const HostServices) {
    if host.is_null() {
        return;
    }
    let services = unsafe { &*host };
    let host = Host {
        max_level: services.max_level,
        log: services.log,
    };
    if HOST.set(host).is_ok() {
        // Fails only if this library (or, statically linked, its executable) already set
        // a global subscriber: then that one keeps the events.
        let _ = tracing::subscriber::set_global_default(Forward { host });
    }
}

fn level_code(level: &Level) -> u32 {
    match *level {
        Level::ERROR => abi::LOG_ERROR,
        Level::WARN => abi::LOG_WARN,
        Level::INFO => abi::LOG_INFO,
        Level::DEBUG => abi::LOG_DEBUG,
        Level::TRACE => abi::LOG_TRACE,
    }
}

/// Forwards events to the host; spans inside a plugin are not forwarded (the host's node
/// span already says where a line comes from).
struct Forward {
    host: Host,
}

impl Subscriber for Forward {
    fn enabled(&self, metadata: &Metadata<'_>) -> bool {
        let max = if is_own(metadata.target()) {
            self.host.max_level
        } else {
            self.host.max_level.min(abi::LOG_WARN)
        };
        level_code(metadata.level()) <= max
    }

    fn register_callsite(
        &self,
        metadata: &'static Metadata<'static>,
    ) -> tracing::subscriber::Interest {
        if self.enabled(metadata) {
            tracing::subscriber::Interest::always()
        } else {
            tracing::subscriber::Interest::never()
        }
    }

    fn max_level_hint(&self) -> Option<LevelFilter> {
        Some(match self.host.max_level {
            0 => LevelFilter::OFF,
            abi::LOG_ERROR => LevelFilter::ERROR,
            abi::LOG_WARN => LevelFilter::WARN,
            abi::LOG_INFO => LevelFilter::INFO,
            abi::LOG_DEBUG => LevelFilter::DEBUG,
            _ => LevelFilter::TRACE,
        })
    }

    fn new_span(&self, _: &Attributes<'_>) -> Id {
        Id::from_u64(1)
    }

    fn record(&self, _: &Id, _: &Record<'_>) {}

    fn record_follows_from(&self, _: &Id, _: &Id) {}

    fn event(&self, event: &Event<'_>) {
        let mut text = Text::default();
        event.record(&mut text);
        let meta = event.metadata();
        // SAFETY: `set_host`'s contract; both strings outlive the call.
        unsafe {
            (self.host.log)(
                level_code(meta.level()),
                RtStr::new(meta.target()),
                RtStr::new(&text.0),
            )
        };
    }

    fn enter(&self, _: &Id) {}

    fn exit(&self, _: &Id) {}
}

/// The message, then ` key=value` for every other field (as `tracing`'s own formatter).
#[derive(Default)]
struct Text(String);

impl Visit for Text {
    fn record_str(&mut self, field: &Field, value: &str) {
        if field.name() == "message" {
            self.0.insert_str(0, value);
        } else {
            let _ = write!(self.0, " {}={value}", field.name());
        }
    }

    fn record_debug(&mut self, field: &Field, value: &dyn std::fmt::Debug) {
        if field.name() == "message" {
            self.0.insert_str(0, &format!("{value:?}"));
        } else {
            let _ = write!(self.0, " {}={value:?}", field.name());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    static SEEN: Mutex<Vec<(u32, String, String)>> = Mutex::new(Vec::new());

    unsafe extern "C" fn capture(level: u32, target: RtStr, msg: RtStr) {
        let (target, msg) = unsafe { (target.as_str().to_string(), msg.as_str().to_string()) };
        SEEN.lock().unwrap().push((level, target, msg));
    }

    #[test]
    fn events_reach_the_host_with_level_target_and_fields_up_to_its_level() {
        static SERVICES: HostServices = HostServices {
            max_level: abi::LOG_INFO,
            log: capture,
        };
        unsafe { set_host(&SERVICES) };
        tracing::warn!(frames = 3, "{} clouds late", 2);
        tracing::info!("read");
        tracing::debug!("not asked for");
        own_crate("some_node_crate");
        tracing::info!(target: "hyper::server", "a dependency's chatter");
        tracing::warn!(target: "hyper::server", "a dependency's warning");
        tracing::info!(target: "some_node_crate::x", "the node's own line");
        let target = module_path!().to_string();
        // Other tests of this binary may log too once the subscriber is global.
        let seen: Vec<_> = SEEN
            .lock()
            .unwrap()
            .iter()
            .filter(|e| e.1 == target)
            .cloned()
            .collect();
        assert_eq!(
            seen,
            vec![
                (
                    abi::LOG_WARN,
                    target.clone(),
                    "2 clouds late frames=3".to_string()
                ),
                (abi::LOG_INFO, target, "read".to_string()),
            ]
        );
    }
}
