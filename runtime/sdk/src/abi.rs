//! The C ABI between the runtime and a plugin library. Only plain C types and byte
//! buffers cross it; no Rust trait objects, `String`, `Vec` or allocator ownership.
//!
//! A plugin exports one entry symbol, an `extern "C" fn() -> *const PluginDecl`: either
//! [`ENTRY_SYMBOL`] followed by `_` and its crate name (what `export_nodes!` writes, e.g.
//! `runtime_plugin_declaration_node_clustering` in `libnode_clustering.so`, so that
//! several node crates link into one executable without a clash), or [`ENTRY_SYMBOL`]
//! itself (a library written by hand, in C or any language). [`entry_symbols`] gives the
//! names a host looks up, in order.
//! The declaration and everything it points to stay valid for the life of the process.
//! `PluginDecl::abi_version` is its first field and is read before anything else, so a
//! host can refuse a library of another ABI without misreading it.
//!
//! Memory rule: a pointer handed to a callee is valid only for the duration of that call.
//! The host copies what it keeps (output payloads, error messages); so does the plugin.

use std::ffi::c_void;

/// Bump on any change to the types in this module.
pub const ABI_VERSION: u32 = 3;

/// The oldest declaration layout a host still loads: version 1 is version 2 without
/// [`PluginDecl::set_host`] (such a library's log lines are its own business); version 2
/// is version 3 without [`OutputSink::reserve`] / [`OutputSink::commit`] (the host appends
/// them to the sink it hands every plugin; an older plugin never reads them).
pub const ABI_VERSION_MIN: u32 = 1;

/// Name of the entry symbol, NUL-terminated for `dlsym`.
pub const ENTRY_SYMBOL: &[u8] = b"runtime_plugin_declaration\0";

/// The entry symbols a host looks up in `lib<crate>.so`, in order, NUL-terminated:
/// `runtime_plugin_declaration_<crate>`, then `runtime_plugin_declaration`.
pub fn entry_symbols(file_name: &str) -> Vec<Vec<u8>> {
    let generic = &ENTRY_SYMBOL[..ENTRY_SYMBOL.len() - 1];
    let stem = file_name
        .strip_prefix(std::env::consts::DLL_PREFIX)
        .unwrap_or(file_name);
    let stem = stem
        .split_once(std::env::consts::DLL_SUFFIX)
        .map_or(stem, |(s, _)| s);
    let mut names = Vec::new();
    if !stem.is_empty() {
        let mut own = generic.to_vec();
        own.push(b'_');
        own.extend(stem.bytes());
        own.push(0);
        names.push(own);
    }
    names.push(ENTRY_SYMBOL.to_vec());
    names
}

/// The entry symbol's type.
pub type EntryFn = unsafe extern "C" fn() -> *const PluginDecl;

/// A borrowed UTF-8 string (not NUL-terminated).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct RtStr {
    pub ptr: *const u8,
    pub len: usize,
}

impl RtStr {
    pub fn new(s: &str) -> RtStr {
        RtStr {
            ptr: s.as_ptr(),
            len: s.len(),
        }
    }

    /// # Safety
    /// `ptr`/`len` must describe readable memory for the returned lifetime.
    pub unsafe fn as_str<'a>(self) -> &'a str {
        if self.ptr.is_null() || self.len == 0 {
            return "";
        }
        let bytes = unsafe { std::slice::from_raw_parts(self.ptr, self.len) };
        std::str::from_utf8(bytes).unwrap_or("<invalid utf-8>")
    }
}

/// One input or output port.
#[repr(C)]
pub struct PortDecl {
    pub name: RtStr,
    /// Schema name (`schemas::Message::SCHEMA.name`), or `any` for inputs that take anything.
    pub schema: RtStr,
    pub schema_version: u32,
    /// Inputs only: the graph must wire it.
    pub required: bool,
}

/// Where a plugin writes an error message; the host copies it.
#[repr(C)]
pub struct ErrorSink {
    pub ctx: *mut c_void,
    pub write: unsafe extern "C" fn(ctx: *mut c_void, msg: RtStr),
}

/// Where a node emits messages; the host copies the payload before returning.
/// `emit` returns [`STATUS_OK`] or [`STATUS_ERROR`] (unknown port, runtime stopping).
///
/// Since ABI 3, zero-copy sending: `reserve(ctx, port, len)` returns a writable buffer of
/// exactly `len` bytes (e.g. in the shared memory a receiver on this machine maps), in
/// which the plugin encodes one message for `port`; `commit(ctx, port)` sends the whole
/// buffer and returns like `emit`. `reserve` returns null when it has no such buffer for
/// this port and length now (not a shared-memory link, a small message, a full pool):
/// then use `emit`. Both may be null (a host or test harness without zero-copy). One
/// reservation at a time: a second `reserve`, or the end of the entry point call,
/// abandons an uncommitted one; the buffer is valid until then.
#[repr(C)]
pub struct OutputSink {
    pub ctx: *mut c_void,
    pub emit: unsafe extern "C" fn(ctx: *mut c_void, port: u32, data: *const u8, len: usize) -> i32,
    pub reserve: Option<unsafe extern "C" fn(ctx: *mut c_void, port: u32, len: usize) -> *mut u8>,
    pub commit: Option<unsafe extern "C" fn(ctx: *mut c_void, port: u32) -> i32>,
}

/// Call succeeded (for `next`: call again).
pub const STATUS_OK: i32 = 0;
/// `next` only: the source has ended.
pub const STATUS_END: i32 = 1;
/// The node returned an error; the message went to the `ErrorSink`.
pub const STATUS_ERROR: i32 = -1;
/// The node panicked; the panic message went to the `ErrorSink`. Its handle may only be destroyed.
pub const STATUS_PANIC: i32 = -2;

/// Opaque node instance.
pub type Handle = *mut c_void;

/// One node kind: its ports, config and entry points.
///
/// # Safety
///
/// What the host guarantees to every entry point, and a plugin may rely on:
/// - `config`, `schema`, `data`/`len`, `out` and `err` are valid (readable; the sinks'
///   functions callable with their `ctx`) for the duration of the call only: copy what
///   you keep;
/// - `h` is a handle this kind's `create` returned and `destroy` has not been called
///   on; calls on one handle never overlap (one thread at a time);
/// - after a call returned [`STATUS_PANIC`], the handle is only passed to `destroy`.
///
/// What the plugin guarantees: the declaration and everything it points to stay valid
/// and unchanged while the library is loaded (the host never unloads it); `emit` and
/// `write` are called only during the call that received the sink; no entry point
/// unwinds across the boundary (the SDK catches panics and returns [`STATUS_PANIC`]).
#[repr(C)]
pub struct NodeKindDecl {
    pub name: RtStr,
    pub description: RtStr,
    pub inputs: *const PortDecl,
    pub n_inputs: usize,
    pub outputs: *const PortDecl,
    pub n_outputs: usize,
    /// JSON object: every config key with its default value.
    pub config_defaults: RtStr,
    /// JSON object: config key → one-line description.
    pub config_docs: RtStr,
    /// Check a config (JSON text) without side effects; status code.
    pub validate: unsafe extern "C" fn(config: RtStr, err: *const ErrorSink) -> i32,
    /// Create an instance from a config (JSON text); null on error.
    pub create: unsafe extern "C" fn(config: RtStr, err: *const ErrorSink) -> Handle,
    /// Deliver one payload that arrived on input `port` (index into `inputs`), with the
    /// schema name the sender declared.
    pub on_input: unsafe extern "C" fn(
        h: Handle,
        port: u32,
        schema: RtStr,
        data: *const u8,
        len: usize,
        out: *const OutputSink,
        err: *const ErrorSink,
    ) -> i32,
    /// Sources (no inputs): produce the next message(s); [`STATUS_END`] when done.
    pub next: unsafe extern "C" fn(h: Handle, out: *const OutputSink, err: *const ErrorSink) -> i32,
    /// End of stream on every input (or, for sources, after `next` ended or a stop): flush.
    pub finish:
        unsafe extern "C" fn(h: Handle, out: *const OutputSink, err: *const ErrorSink) -> i32,
    /// Free the instance; `h` is not used again.
    pub destroy: unsafe extern "C" fn(h: Handle),
}

/// What the entry symbol returns.
///
/// # Safety
///
/// Valid for the life of the process, `abi_version` first in every ABI version (a host
/// reads it before anything else), `kinds` pointing at `n_kinds` declarations.
#[repr(C)]
pub struct PluginDecl {
    /// Must stay the first field.
    pub abi_version: u32,
    pub sdk_version: RtStr,
    pub kinds: *const NodeKindDecl,
    pub n_kinds: usize,
    /// Since ABI 2; may be null. Called once by the host, right after the entry symbol and
    /// before any other entry point, with the services the host offers for the rest of
    /// the process (the pointer stays valid until exit).
    pub set_host: Option<unsafe extern "C" fn(host: *const HostServices)>,
}

/// Log levels of [`HostServices::log`]: the `tracing` levels, most severe first.
pub const LOG_ERROR: u32 = 1;
pub const LOG_WARN: u32 = 2;
pub const LOG_INFO: u32 = 3;
pub const LOG_DEBUG: u32 = 4;
pub const LOG_TRACE: u32 = 5;

/// What the host offers a plugin (ABI 2).
///
/// # Safety
///
/// `log` may be called from any thread at any time after `set_host`; the host copies
/// `target` and `msg` before returning. A line logged during an entry point call is
/// attributed to the node of that call (the host's span), a line from a plugin's own
/// thread to no node.
#[repr(C)]
pub struct HostServices {
    /// The most verbose level the host may print (`LOG_*`, 0 = none): a plugin need not
    /// format a line above it. The host filters again (per target, per node).
    pub max_level: u32,
    /// One log line: level (`LOG_*`), where in the plugin (its module path), the text.
    pub log: unsafe extern "C" fn(level: u32, target: RtStr, msg: RtStr),
}
