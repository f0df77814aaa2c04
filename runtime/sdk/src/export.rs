//! Turns a [`Node`] implementation into the C declaration table of [`crate::abi`].
//! Every entry point catches panics: a panic never unwinds into the runtime.

use crate::abi::*;
use crate::node::{Input, Node, NodeError, Output, Poll, Port};
use std::ffi::c_void;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The owned backing store of a [`PluginDecl`]; built once per library and never freed.
pub struct Declaration {
    decl: PluginDecl,
    _kinds: Vec<NodeKindDecl>,
    _kept: Vec<KindGlue>,
}

// SAFETY: the declaration is immutable after construction; its raw pointers point into
// the owned data kept alongside it.
unsafe impl Send for Declaration {}
unsafe impl Sync for Declaration {}

impl Declaration {
    pub fn new(kinds: Vec<KindGlue>) -> Declaration {
        let decls: Vec<NodeKindDecl> = kinds.iter().map(KindGlue::decl).collect();
        let decl = PluginDecl {
            abi_version: ABI_VERSION,
            sdk_version: RtStr::new(crate::SDK_VERSION),
            kinds: decls.as_ptr(),
            n_kinds: decls.len(),
            set_host: Some(crate::log::set_host),
        };
        Declaration {
            decl,
            _kinds: decls,
            _kept: kinds,
        }
    }

    pub fn as_ptr(&self) -> *const PluginDecl {
        &self.decl
    }
}

/// One node kind's strings, ports and entry points.
pub struct KindGlue {
    name: &'static str,
    description: &'static str,
    inputs: Vec<PortDecl>,
    outputs: Vec<PortDecl>,
    config_defaults: String,
    config_docs: String,
    validate: unsafe extern "C" fn(RtStr, *const ErrorSink) -> i32,
    create: unsafe extern "C" fn(RtStr, *const ErrorSink) -> Handle,
    on_input: unsafe extern "C" fn(
        Handle,
        u32,
        RtStr,
        *const u8,
        usize,
        *const OutputSink,
        *const ErrorSink,
    ) -> i32,
    next: unsafe extern "C" fn(Handle, *const OutputSink, *const ErrorSink) -> i32,
    finish: unsafe extern "C" fn(Handle, *const OutputSink, *const ErrorSink) -> i32,
    destroy: unsafe extern "C" fn(Handle),
}

impl KindGlue {
    fn decl(&self) -> NodeKindDecl {
        NodeKindDecl {
            name: RtStr::new(self.name),
            description: RtStr::new(self.description),
            inputs: self.inputs.as_ptr(),
            n_inputs: self.inputs.len(),
            outputs: self.outputs.as_ptr(),
            n_outputs: self.outputs.len(),
            config_defaults: RtStr::new(&self.config_defaults),
            config_docs: RtStr::new(&self.config_docs),
            validate: self.validate,
            create: self.create,
            on_input: self.on_input,
            next: self.next,
            finish: self.finish,
            destroy: self.destroy,
        }
    }
}

fn port_decls(ports: &[Port]) -> Vec<PortDecl> {
    ports
        .iter()
        .map(|p| PortDecl {
            name: RtStr::new(p.name),
            schema: RtStr::new(p.schema.name),
            schema_version: p.schema.version,
            required: p.required,
        })
        .collect()
}

/// The declaration of node kind `N`.
pub fn kind<N: Node>() -> KindGlue {
    let defaults = serde_json::to_string(&N::Config::default()).unwrap_or_else(|_| "{}".into());
    let docs: serde_json::Map<String, serde_json::Value> = N::config_docs()
        .into_iter()
        .map(|(k, v)| (k.to_string(), v.into()))
        .collect();
    KindGlue {
        name: N::KIND,
        description: N::DESCRIPTION,
        inputs: port_decls(&N::inputs()),
        outputs: port_decls(&N::outputs()),
        config_defaults: defaults,
        config_docs: serde_json::Value::Object(docs).to_string(),
        validate: validate::<N>,
        create: create::<N>,
        on_input: on_input::<N>,
        next: next::<N>,
        finish: finish::<N>,
        destroy: destroy::<N>,
    }
}

/// A live node with the port tables its `Output`s refer to.
struct Instance<N> {
    node: N,
    inputs: Vec<Port>,
    outputs: Vec<Port>,
}

fn report(err: *const ErrorSink, msg: &str) {
    if let Some(sink) = unsafe { err.as_ref() } {
        unsafe { (sink.write)(sink.ctx, RtStr::new(msg)) }
    }
}

/// The text a panic was raised with (`panic!("…")` carries a `&str` or a `String`); also
/// for a library that catches panics of its own (hdbscan's).
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "non-string panic payload".into())
}

/// Run `f`, turning errors and panics into status codes plus a message.
fn guarded(err: *const ErrorSink, f: impl FnOnce() -> Result<i32, NodeError>) -> i32 {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            report(err, &e.0);
            STATUS_ERROR
        }
        Err(payload) => {
            report(err, &format!("panicked: {}", panic_text(payload.as_ref())));
            STATUS_PANIC
        }
    }
}

/// Parse a node config from JSON, naming the offending key.
pub fn parse_config<C: serde::de::DeserializeOwned>(json: &str) -> Result<C, NodeError> {
    let de = &mut serde_json::Deserializer::from_str(json);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let mut inner = e.into_inner().to_string();
        // serde_json appends a position in the JSON text we built ourselves: useless to a user.
        if let Some(at) = inner.rfind(" at line ") {
            inner.truncate(at);
        }
        if path == "." || path.is_empty() {
            NodeError::new(format!("config: {inner}"))
        } else {
            NodeError::new(format!("config.{path}: {inner}"))
        }
    })
}

/// # Safety
///
/// Called by the host under the contract of [`NodeKindDecl`](crate::abi::NodeKindDecl)
/// (pointers valid for the call, a live handle of this kind, one call at a time).
unsafe extern "C" fn validate<N: Node>(config: RtStr, err: *const ErrorSink) -> i32 {
    guarded(err, || {
        let config: N::Config = parse_config(unsafe { config.as_str() })?;
        N::validate(&config)?;
        Ok(STATUS_OK)
    })
}

/// # Safety
///
/// Called by the host under the contract of [`NodeKindDecl`](crate::abi::NodeKindDecl)
/// (pointers valid for the call, a live handle of this kind, one call at a time).
unsafe extern "C" fn create<N: Node>(config: RtStr, err: *const ErrorSink) -> Handle {
    let mut handle: Handle = std::ptr::null_mut();
    guarded(err, || {
        let config: N::Config = parse_config(unsafe { config.as_str() })?;
        let node = N::checked(config)?;
        let instance = Instance {
            node,
            inputs: N::inputs(),
            outputs: N::outputs(),
        };
        handle = Box::into_raw(Box::new(instance)) as *mut c_void;
        Ok(STATUS_OK)
    });
    handle
}

/// The sinks of a call, as the ABI passes them.
type OutPtr = *const OutputSink;
type ErrPtr = *const ErrorSink;

unsafe fn instance<'a, N>(h: Handle) -> &'a mut Instance<N> {
    unsafe { &mut *(h as *mut Instance<N>) }
}

/// # Safety
///
/// Called by the host under the contract of [`NodeKindDecl`](crate::abi::NodeKindDecl)
/// (pointers valid for the call, a live handle of this kind, one call at a time).
unsafe extern "C" fn on_input<N: Node>(
    h: Handle,
    port: u32,
    schema: RtStr,
    data: *const u8,
    len: usize,
    out: OutPtr,
    err: ErrPtr,
) -> i32 {
    guarded(err, || {
        let inst = unsafe { instance::<N>(h) };
        let port_name = inst
            .inputs
            .get(port as usize)
            .map(|p| p.name)
            .ok_or_else(|| NodeError::new(format!("no input port with index {port}")))?;
        let bytes = if len == 0 {
            &[][..]
        } else {
            unsafe { std::slice::from_raw_parts(data, len) }
        };
        let input = Input {
            port: port_name,
            schema: unsafe { schema.as_str() },
            bytes,
        };
        let sink = unsafe { &*out };
        let mut output = Output {
            sink,
            ports: &inst.outputs,
        };
        inst.node.on_input(input, &mut output)?;
        Ok(STATUS_OK)
    })
}

/// Calls `f` with the node of handle `h` and its output, guarded: what `next` and
/// `finish` share.
///
/// # Safety
///
/// As the [`NodeKindDecl`](crate::abi::NodeKindDecl) calls: `h` a live handle of kind
/// `N`, `out` and `err` valid for the call, one call at a time.
unsafe fn with_output<N: Node>(
    h: Handle,
    out: *const OutputSink,
    err: *const ErrorSink,
    f: impl FnOnce(&mut N, &mut Output<'_>) -> Result<i32, NodeError>,
) -> i32 {
    guarded(err, || {
        let inst = unsafe { instance::<N>(h) };
        let mut output = Output {
            sink: unsafe { &*out },
            ports: &inst.outputs,
        };
        f(&mut inst.node, &mut output)
    })
}

/// # Safety
///
/// Called by the host under the contract of [`NodeKindDecl`](crate::abi::NodeKindDecl)
/// (pointers valid for the call, a live handle of this kind, one call at a time).
unsafe extern "C" fn next<N: Node>(h: Handle, out: OutPtr, err: ErrPtr) -> i32 {
    // SAFETY: the host's contract, as for this function.
    unsafe {
        with_output::<N>(h, out, err, |node, output| {
            Ok(match node.next(output)? {
                Poll::Ready => STATUS_OK,
                Poll::Done => STATUS_END,
            })
        })
    }
}

/// # Safety
///
/// Called by the host under the contract of [`NodeKindDecl`](crate::abi::NodeKindDecl)
/// (pointers valid for the call, a live handle of this kind, one call at a time).
unsafe extern "C" fn finish<N: Node>(h: Handle, out: OutPtr, err: ErrPtr) -> i32 {
    // SAFETY: the host's contract, as for this function.
    unsafe {
        with_output::<N>(h, out, err, |node, output| {
            node.finish(output)?;
            Ok(STATUS_OK)
        })
    }
}

/// # Safety
///
/// Called by the host under the contract of [`NodeKindDecl`](crate::abi::NodeKindDecl)
/// (pointers valid for the call, a live handle of this kind, one call at a time).
unsafe extern "C" fn destroy<N: Node>(h: Handle) {
    if h.is_null() {
        return;
    }
    // A node whose Drop panics must not take the runtime down; leak it instead.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        drop(unsafe { Box::from_raw(h as *mut Instance<N>) })
    }));
}
