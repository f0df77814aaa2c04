//! Drive a node library through its exported C declaration, as the runtime does: for the
//! ABI tests of node crates (`runtime_sdk::testing`), so that each crate checks what the
//! runtime will see — its declared ports and config, its errors through the `ErrorSink`,
//! its outputs through the `OutputSink` — without a hand-written copy of the callbacks.
//!
//! ```ignore
//! let plugin = Plugin::new(crate::runtime_plugin_declaration);
//! let node = plugin.kind("denoise").create(r#"{"voxel": 0.1}"#)?;
//! let call = node.deliver(0, &cloud);
//! assert_eq!(call.status, STATUS_OK, "{}", call.error);
//! ```

pub mod algo;
pub mod corpus;
pub mod eval;
pub mod shared_data;

use crate::abi::*;
use schemas::Message;
use std::ffi::c_void;

/// What one call returned: its status, the text the node wrote to the `ErrorSink`, and
/// the messages it emitted as (output port, bytes).
#[derive(Debug, Default)]
pub struct Call {
    pub status: i32,
    pub error: String,
    pub outputs: Vec<(u32, Vec<u8>)>,
}

impl Call {
    /// (status, error text, outputs): for tests that destructure a call.
    pub fn parts(self) -> (i32, String, Vec<(u32, Vec<u8>)>) {
        (self.status, self.error, self.outputs)
    }

    /// The outputs of `port` decoded as `T` (panics on a payload that does not decode:
    /// in a test, that is the failure).
    pub fn decoded<T: Message>(&self, port: u32) -> Vec<T> {
        self.outputs
            .iter()
            .filter(|(p, _)| *p == port)
            .map(|(_, bytes)| schemas::decode::<T>(bytes).expect("an output that decodes"))
            .collect()
    }
}

/// A node library's declaration.
pub struct Plugin {
    decl: &'static PluginDecl,
}

impl Plugin {
    /// From the library's entry function (`crate::runtime_plugin_declaration`).
    pub fn new(entry: extern "C" fn() -> *const PluginDecl) -> Plugin {
        let ptr = entry();
        assert!(!ptr.is_null(), "the entry point returned no declaration");
        // SAFETY: the entry point returns a declaration valid for the process's life.
        Plugin {
            decl: unsafe { &*ptr },
        }
    }

    pub fn abi_version(&self) -> u32 {
        self.decl.abi_version
    }

    /// Every declared kind.
    pub fn kinds(&self) -> Vec<Kind> {
        // SAFETY: `kinds`/`n_kinds` describe the declaration's static table.
        let decls: &'static [NodeKindDecl] =
            unsafe { std::slice::from_raw_parts(self.decl.kinds, self.decl.n_kinds) };
        decls.iter().map(|decl| Kind { decl }).collect()
    }

    /// The kind named `name` (panics, listing the declared names, when there is none).
    pub fn kind(&self, name: &str) -> Kind {
        let kinds = self.kinds();
        let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
        kinds
            .into_iter()
            .find(|k| k.name() == name)
            .unwrap_or_else(|| panic!("no node kind `{name}` in this library: {names:?}"))
    }

    /// The library's one kind, which must be named `name` (panics when the library
    /// declares another number of kinds, or another name).
    pub fn only_kind(&self, name: &str) -> Kind {
        let kinds = self.kinds();
        let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
        assert_eq!(names, [name], "the kinds this library declares");
        kinds[0]
    }
}

/// One declared node kind.
#[derive(Clone, Copy)]
pub struct Kind {
    decl: &'static NodeKindDecl,
}

/// A declared port: (name, schema, required), borrowed from the static declaration.
pub type PortInfo = (&'static str, &'static str, bool);

fn ports(p: *const PortDecl, n: usize) -> Vec<PortInfo> {
    // SAFETY: `p`/`n` describe the declaration's static port table, whose strings live
    // as long as the loaded library (for the process).
    let decls: &'static [PortDecl] = unsafe { std::slice::from_raw_parts(p, n) };
    decls
        .iter()
        .map(|d| unsafe { (d.name.as_str(), d.schema.as_str(), d.required) })
        .collect()
}

impl Kind {
    pub fn name(&self) -> &'static str {
        // SAFETY: static strings of the declaration.
        unsafe { self.decl.name.as_str() }
    }

    pub fn description(&self) -> &'static str {
        unsafe { self.decl.description.as_str() }
    }

    pub fn inputs(&self) -> Vec<PortInfo> {
        ports(self.decl.inputs, self.decl.n_inputs)
    }

    pub fn outputs(&self) -> Vec<PortInfo> {
        ports(self.decl.outputs, self.decl.n_outputs)
    }

    /// The declared config defaults (JSON object).
    pub fn config_defaults(&self) -> serde_json::Value {
        serde_json::from_str(unsafe { self.decl.config_defaults.as_str() })
            .expect("config defaults are JSON")
    }

    /// The declared config docs (JSON object: key → text).
    pub fn config_docs(&self) -> serde_json::Value {
        serde_json::from_str(unsafe { self.decl.config_docs.as_str() })
            .expect("config docs are JSON")
    }

    /// `validate` on a config (JSON text): Ok, or the error text.
    pub fn validate(&self, config: &str) -> Result<(), String> {
        let mut error = String::new();
        let sink = error_sink(&mut error);
        // SAFETY: the config and sink outlive the call.
        let status = unsafe { (self.decl.validate)(RtStr::new(config), &sink) };
        if status == STATUS_OK {
            Ok(())
        } else {
            Err(error)
        }
    }

    /// `create` from a config (JSON text): the instance, or the error text.
    pub fn create(&self, config: &str) -> Result<Instance, String> {
        let mut error = String::new();
        let sink = error_sink(&mut error);
        // SAFETY: the config and sink outlive the call.
        let handle = unsafe { (self.decl.create)(RtStr::new(config), &sink) };
        if handle.is_null() {
            Err(error)
        } else {
            Ok(Instance {
                decl: self.decl,
                handle,
            })
        }
    }
}

/// A created node; destroyed on drop.
pub struct Instance {
    decl: &'static NodeKindDecl,
    handle: Handle,
}

impl Instance {
    /// `on_input` with `msg` encoded as the runtime would, declared as its own schema.
    pub fn deliver<T: Message>(&mut self, port: u32, msg: &T) -> Call {
        let bytes = schemas::encode(msg).expect("an encodable message");
        self.deliver_bytes(port, T::SCHEMA.name, &bytes)
    }

    /// `on_input` with raw bytes declared as schema `schema` (wrong schemas, bad payloads).
    pub fn deliver_bytes(&mut self, port: u32, schema: &str, bytes: &[u8]) -> Call {
        let (decl, handle) = (self.decl, self.handle);
        call(|out, err| unsafe {
            (decl.on_input)(
                handle,
                port,
                RtStr::new(schema),
                bytes.as_ptr(),
                bytes.len(),
                out,
                err,
            )
        })
    }

    /// `next` (sources).
    #[allow(clippy::should_implement_trait)] // the ABI's name; not an iterator (a Call, not an Option)
    pub fn next(&mut self) -> Call {
        let (decl, handle) = (self.decl, self.handle);
        call(|out, err| unsafe { (decl.next)(handle, out, err) })
    }

    /// `next` until it ends or fails (at most `limit` calls): every output, and the
    /// last call (its status tells which).
    pub fn drain(&mut self, limit: usize) -> (Vec<(u32, Vec<u8>)>, Call) {
        let mut outputs = Vec::new();
        for _ in 0..limit {
            let mut c = self.next();
            outputs.append(&mut c.outputs);
            if c.status != STATUS_OK {
                return (outputs, c);
            }
        }
        panic!("the source did not end within {limit} calls of next");
    }

    /// `finish` (end of stream).
    pub fn finish(&mut self) -> Call {
        let (decl, handle) = (self.decl, self.handle);
        call(|out, err| unsafe { (decl.finish)(handle, out, err) })
    }
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // SAFETY: static string of the declaration.
        write!(f, "Instance of `{}`", unsafe { self.decl.name.as_str() })
    }
}

impl std::fmt::Debug for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Kind `{}`", self.name())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the handle came from this kind's `create` and is destroyed once.
        unsafe { (self.decl.destroy)(self.handle) }
    }
}

/// # Safety
///
/// `ctx` is the `String` of [`error_sink`] and `msg` valid, for the call (the ABI's sink contract).
pub(crate) unsafe extern "C" fn collect_error(ctx: *mut c_void, msg: RtStr) {
    // SAFETY: ctx is the `String` of `error_sink`, alive for the call.
    unsafe { (*(ctx as *mut String)).push_str(msg.as_str()) }
}

/// # Safety
///
/// `ctx` is the outputs `Vec` of [`call`] and `data`/`len` readable, for the call.
pub(crate) unsafe extern "C" fn collect_output(
    ctx: *mut c_void,
    port: u32,
    data: *const u8,
    len: usize,
) -> i32 {
    // SAFETY: ctx is the outputs `Vec` of `call`; data/len the node's payload for this call.
    let out = unsafe { &mut *(ctx as *mut Vec<(u32, Vec<u8>)>) };
    out.push((
        port,
        unsafe { std::slice::from_raw_parts(data, len) }.to_vec(),
    ));
    STATUS_OK
}

fn error_sink(error: &mut String) -> ErrorSink {
    ErrorSink {
        ctx: error as *mut String as *mut c_void,
        write: collect_error,
    }
}

fn call(f: impl FnOnce(&OutputSink, &ErrorSink) -> i32) -> Call {
    let mut c = Call::default();
    let err = error_sink(&mut c.error);
    let out = OutputSink {
        ctx: &mut c.outputs as *mut _ as *mut c_void,
        emit: collect_output,
        reserve: None,
        commit: None,
    };
    c.status = f(&out, &err);
    c
}

/// What the runtime's validate glue does with a graph's config: parse the JSON (errors
/// name the key path), then `Node::validate`. For the config tests of node crates.
pub fn validate_json<N: crate::Node>(json: &str) -> Result<(), crate::NodeError> {
    let config: N::Config = crate::export::parse_config(json)?;
    N::validate(&config)
}

/// The config an empty graph `config:` gives, asserted to be `C::default()` (what
/// `runtime nodes` lists as the defaults).
pub fn empty_config<C>() -> C
where
    C: serde::de::DeserializeOwned + Default + PartialEq + std::fmt::Debug,
{
    let config: C = serde_json::from_str("{}").expect("empty config");
    assert_eq!(config, C::default());
    config
}

/// The error of a config that must not validate (panics, naming the JSON, if it does).
pub fn config_error<N: crate::Node>(json: &str) -> String {
    validate_json::<N>(json).expect_err(json).0
}

/// Asserts that `config_docs` documents every key of the default config, and no other.
pub fn assert_config_documented<N: crate::Node>() {
    let documented: Vec<&str> = N::config_docs().into_iter().map(|(k, _)| k).collect();
    let value = serde_json::to_value(N::Config::default()).expect("serialisable");
    let keys: Vec<&str> = value
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(documented.len(), keys.len(), "{documented:?} vs {keys:?}");
    assert!(keys.iter().all(|k| documented.contains(k)), "{keys:?}");
}

/// Writes `report` with [`crate::write_json_report`] below a fresh temporary folder (the
/// parent folders must be created), checks that a path under a file fails with an error
/// naming the key and the path, and returns the JSON as written. For evaluator tests.
pub fn written_json_report<T: serde::Serialize>(name: &str, report: &T) -> serde_json::Value {
    let dir = std::env::temp_dir().join(format!("{name}-report-{}", std::process::id()));
    let path = dir.join("a/b/report.json");
    crate::write_json_report("report", &path, report).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let value = serde_json::from_str(&text).unwrap();
    // A file where a folder is needed: the error names the key and the path.
    let blocked = path.join("nested.json");
    let err = crate::write_json_report("report", &blocked, report)
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("config.report") && err.contains(&blocked.display().to_string()),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
    value
}

/// Asserts a listening node's `bind` rule ([`crate::listen`]): each non-loopback address
/// is refused, naming `allow_remote`, by `check` and by `create` (before opening
/// anything), and passes `check` with `allow_remote: true`. Both take the config JSON.
pub fn assert_remote_bind_needs_allow_remote(
    check: impl Fn(&str) -> Result<(), crate::NodeError>,
    create_fails: impl Fn(&str) -> bool,
) {
    for bind in ["0.0.0.0", "192.168.1.20", "::"] {
        let err = check(&format!(r#"{{"bind": "{bind}"}}"#)).unwrap_err().0;
        assert!(
            err.starts_with("config.bind:") && err.contains("allow_remote: true"),
            "{err}"
        );
        assert!(
            create_fails(&format!(r#"{{"bind": "{bind}", "port": 0}}"#)),
            "{bind}"
        );
        let allowed = format!(r#"{{"bind": "{bind}", "allow_remote": true}}"#);
        assert!(check(&allowed).is_ok(), "{allowed}");
    }
}

/// The error of `create` on a port another socket holds (on 127.0.0.1): the port and the
/// message, for the caller's own wording checks. Panics if `create` succeeds.
pub fn taken_port_error(create: impl FnOnce(u16) -> Result<(), crate::NodeError>) -> (u16, String) {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port();
    (port, create(port).expect_err("port is taken").0)
}

/// The serde error of a config JSON that must not parse as `C` (panics, naming the JSON,
/// if it does): for typo and bad-variant checks.
pub fn parse_error<C: serde::de::DeserializeOwned + std::fmt::Debug>(json: &str) -> String {
    serde_json::from_str::<C>(json).expect_err(json).to_string()
}

/// Asserts that `check` refuses each `(json, key)` config with an error that starts with
/// `key` (showing the JSON and the error when not).
pub fn assert_errors_start_with<E: std::fmt::Display>(
    cases: &[(&str, &str)],
    check: impl Fn(&str) -> Result<(), E>,
) {
    for (json, key) in cases {
        let err = match check(json) {
            Ok(()) => panic!("{json}: accepted, expected an error starting with {key}"),
            Err(e) => e.to_string(),
        };
        assert!(err.starts_with(key), "{json}: {err}");
    }
}

/// `$RUNTIME_PYTHON` (default `python3`) if it can run `import`; otherwise `None` after a
/// skip note on stderr naming `needs` (what to install), or a failure when the environment
/// variable `require` is `1` (CI sets it where the modules are installed).
pub fn python_or_skip(import: &str, needs: &str, require: &str) -> Option<String> {
    let python = std::env::var("RUNTIME_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = std::process::Command::new(&python)
        .args(["-c", import])
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some(python);
    }
    assert!(
        std::env::var(require).as_deref() != Ok("1"),
        "{require}=1 but `{python}` cannot `{import}` (needs {needs})"
    );
    eprintln!("SKIPPED: `{python}` cannot `{import}` (needs {needs}; set RUNTIME_PYTHON)");
    None
}

/// `text` (an error, a summary) contains every one of `parts`; the failure names the
/// first part missing and shows the whole text.
#[track_caller]
pub fn assert_mentions(text: &str, parts: &[&str]) {
    for part in parts {
        assert!(text.contains(part), "{part:?} not in {text:?}");
    }
}
