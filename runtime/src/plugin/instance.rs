//! Calling into node instances: the host's side of the sinks, panics caught at the
//! boundary, failures told apart from errors.

use super::Kind;
use runtime_sdk::abi::{self, ErrorSink, Handle, OutputSink, RtStr};
use std::ffi::c_void;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;

pub(super) fn call_guarded<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    // The SDK catches panics inside the plugin; this catches a plugin that did not use it
    // (or a host callback that panicked on our side of the boundary).
    catch_unwind(AssertUnwindSafe(f)).map_err(|_| "panicked across the plugin boundary".to_string())
}

unsafe extern "C" fn write_error(ctx: *mut c_void, msg: RtStr) {
    let target = unsafe { &mut *(ctx as *mut String) };
    target.push_str(unsafe { msg.as_str() });
}

pub(super) fn error_sink(target: &mut String) -> ErrorSink {
    ErrorSink {
        ctx: target as *mut String as *mut c_void,
        write: write_error,
    }
}

/// The host's handler for a node's outputs. `emit` takes a payload (copied before it
/// returns); `reserve` / `commit` are ABI 3's zero-copy sending, offered only when
/// `zero_copy` says so (the plugin encodes into the reserved buffer, `commit` sends it).
pub trait Emit {
    fn emit(&mut self, port: u32, data: &[u8]) -> bool;
    /// Whether this handler offers `reserve` at all (else the sink's fields are null).
    fn zero_copy(&self) -> bool {
        false
    }
    /// A writable buffer of exactly `len` bytes for one message on `port`, valid until
    /// `commit` or the next `reserve`; None: use `emit`.
    fn reserve(&mut self, _port: u32, _len: usize) -> Option<*mut u8> {
        None
    }
    /// Send the reserved buffer on `port`; false without a reservation for that port.
    fn commit(&mut self, _port: u32) -> bool {
        false
    }
}

/// Any `(port index, payload) -> accepted` closure is an emitter without zero-copy.
impl<F: FnMut(u32, &[u8]) -> bool> Emit for F {
    fn emit(&mut self, port: u32, data: &[u8]) -> bool {
        self(port, data)
    }
}

/// The host's handler for a node's outputs, as the entry points take it.
pub type EmitFn<'a> = dyn Emit + 'a;

/// # Safety
/// `ctx` is the `OutputSink::ctx` that `Instance::call` built: a live `&mut &mut EmitFn`
/// for the duration of the entry point call the trampolines run in.
unsafe fn emitter<'a>(ctx: *mut c_void) -> &'a mut EmitFn<'a> {
    unsafe { &mut **(ctx as *mut &mut EmitFn<'_>) }
}

unsafe extern "C" fn emit_trampoline(
    ctx: *mut c_void,
    port: u32,
    data: *const u8,
    len: usize,
) -> i32 {
    let emit = unsafe { emitter(ctx) };
    let bytes = if len == 0 {
        &[][..]
    } else {
        unsafe { std::slice::from_raw_parts(data, len) }
    };
    // Never unwind into the plugin.
    match catch_unwind(AssertUnwindSafe(|| emit.emit(port, bytes))) {
        Ok(true) => abi::STATUS_OK,
        _ => abi::STATUS_ERROR,
    }
}

unsafe extern "C" fn reserve_trampoline(ctx: *mut c_void, port: u32, len: usize) -> *mut u8 {
    let emit = unsafe { emitter(ctx) };
    catch_unwind(AssertUnwindSafe(|| emit.reserve(port, len)))
        .ok()
        .flatten()
        .unwrap_or(std::ptr::null_mut())
}

unsafe extern "C" fn commit_trampoline(ctx: *mut c_void, port: u32) -> i32 {
    let emit = unsafe { emitter(ctx) };
    match catch_unwind(AssertUnwindSafe(|| emit.commit(port))) {
        Ok(true) => abi::STATUS_OK,
        _ => abi::STATUS_ERROR,
    }
}

/// How a call into a node failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    Error(String),
    Panic(String),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Error(e) => write!(f, "error: {e}"),
            Failure::Panic(e) => f.write_str(e),
        }
    }
}

/// A live node. Used from one thread at a time.
pub struct Instance {
    pub kind: Arc<Kind>,
    handle: Handle,
}

// SAFETY: a node instance is `Send` by the SDK's `Node: Send` bound, and the runtime calls
// it from one thread at a time.
unsafe impl Send for Instance {}

impl Instance {
    pub fn create(kind: &Arc<Kind>, config: &serde_json::Value) -> Result<Instance, String> {
        let json = config.to_string();
        let mut err = String::new();
        let handle = call_guarded(|| unsafe {
            (kind.decl.create)(RtStr::new(&json), &error_sink(&mut err))
        })?;
        if handle.is_null() {
            return Err(if err.is_empty() {
                "the node refused its config".into()
            } else {
                err
            });
        }
        Ok(Instance {
            kind: kind.clone(),
            handle,
        })
    }

    /// Call into the node with an output sink and an error sink; map the status.
    fn call(
        &mut self,
        emit: &mut EmitFn<'_>,
        f: impl FnOnce(Handle, *const OutputSink, *const ErrorSink) -> i32,
    ) -> Result<i32, Failure> {
        let mut err = String::new();
        let zero_copy = emit.zero_copy();
        let mut emit_ref: &mut EmitFn<'_> = emit;
        let out = OutputSink {
            ctx: &mut emit_ref as *mut _ as *mut c_void,
            emit: emit_trampoline,
            reserve: zero_copy.then_some(reserve_trampoline as _),
            commit: zero_copy.then_some(commit_trampoline as _),
        };
        let handle = self.handle;
        let status = call_guarded(|| f(handle, &out, &error_sink(&mut err)));
        match status {
            Ok(s) if s >= 0 => Ok(s),
            Ok(abi::STATUS_PANIC) => Err(Failure::Panic(err)),
            Ok(_) => Err(Failure::Error(err)),
            Err(p) => Err(Failure::Panic(p)),
        }
    }

    pub fn on_input(
        &mut self,
        port: u32,
        schema: &str,
        data: &[u8],
        emit: &mut EmitFn<'_>,
    ) -> Result<(), Failure> {
        let on_input = self.kind.decl.on_input;
        self.call(emit, |h, out, err| unsafe {
            on_input(
                h,
                port,
                RtStr::new(schema),
                data.as_ptr(),
                data.len(),
                out,
                err,
            )
        })
        .map(|_| ())
    }

    /// `Ok(true)` while the source has more to give.
    pub fn next(&mut self, emit: &mut EmitFn<'_>) -> Result<bool, Failure> {
        let next = self.kind.decl.next;
        self.call(emit, |h, out, err| unsafe { next(h, out, err) })
            .map(|s| s != abi::STATUS_END)
    }

    pub fn finish(&mut self, emit: &mut EmitFn<'_>) -> Result<(), Failure> {
        let finish = self.kind.decl.finish;
        self.call(emit, |h, out, err| unsafe { finish(h, out, err) })
            .map(|_| ())
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let _ = call_guarded(|| unsafe { (self.kind.decl.destroy)(self.handle) });
    }
}
