//! The author-facing side: the `Node` trait and typed message helpers.

use crate::abi::{self, OutputSink, STATUS_OK};
use schemas::{ANY, Message, SchemaId};
use serde::{Serialize, de::DeserializeOwned};

/// An error a node reports. Its text reaches the user with the node id in front.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeError(pub String);

impl NodeError {
    pub fn new(msg: impl Into<String>) -> Self {
        NodeError(msg.into())
    }
}

impl std::fmt::Display for NodeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl<E: std::error::Error> From<E> for NodeError {
    fn from(e: E) -> Self {
        NodeError(e.to_string())
    }
}

/// A port declaration: name, schema, and (inputs) whether the graph must wire it.
#[derive(Clone, Debug)]
pub struct Port {
    pub name: &'static str,
    pub schema: SchemaId,
    pub required: bool,
}

impl Port {
    /// A port carrying message type `T`.
    pub fn of<T: Message>(name: &'static str) -> Port {
        Port {
            name,
            schema: T::SCHEMA,
            required: true,
        }
    }

    /// An input that accepts any schema (generic sinks). Decode with [`Input::decode`] or
    /// read [`Input::schema`].
    pub fn any(name: &'static str) -> Port {
        Port {
            name,
            schema: ANY,
            required: true,
        }
    }

    /// A port with an explicit schema id (custom schemas outside the `schemas` crate).
    pub fn with_schema(name: &'static str, schema: SchemaId) -> Port {
        Port {
            name,
            schema,
            required: true,
        }
    }

    /// An input the graph may leave unwired.
    pub fn optional(mut self) -> Port {
        self.required = false;
        self
    }
}

/// What `next` tells the runtime.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Poll {
    /// Call again (the runtime paces calls by the node's `rate_hz`).
    Ready,
    /// The source has ended: the runtime calls `finish` and sends end-of-stream.
    Done,
}

/// A node kind. Implement it, then export with [`export_nodes!`](crate::export_nodes).
pub trait Node: Sized + Send + 'static {
    /// Deserialized from the graph's `config:` map. Use `#[serde(default, deny_unknown_fields)]`
    /// so that typos are errors and `runtime nodes` can list the defaults.
    type Config: Serialize + DeserializeOwned + Default;
    /// The name graphs use in `plugin:`.
    const KIND: &'static str;
    const DESCRIPTION: &'static str = "";

    fn inputs() -> Vec<Port> {
        Vec::new()
    }
    fn outputs() -> Vec<Port> {
        Vec::new()
    }
    /// One line per config key, shown by `runtime nodes`.
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        Vec::new()
    }
    /// Reject a config without side effects (`runtime check` calls this, not `new`).
    fn validate(_config: &Self::Config) -> Result<(), NodeError> {
        Ok(())
    }
    /// Build the node from a config that [`validate`](Node::validate) accepted: the
    /// runtime calls `validate` once, then `new`, so `new` need not check again.
    /// Library users building a node from a config of their own call
    /// [`checked`](Node::checked).
    fn new(config: Self::Config) -> Result<Self, NodeError>;
    /// [`validate`](Node::validate), then [`new`](Node::new): what the runtime does.
    fn checked(config: Self::Config) -> Result<Self, NodeError> {
        Self::validate(&config)?;
        Self::new(config)
    }

    /// One message on an input.
    fn on_input(&mut self, input: Input<'_>, _out: &mut Output<'_>) -> Result<(), NodeError> {
        Err(NodeError::new(format!(
            "node kind `{}` takes no input (got one on `{}`)",
            Self::KIND,
            input.port
        )))
    }
    /// Sources only (nodes without inputs): produce the next message(s).
    fn next(&mut self, _out: &mut Output<'_>) -> Result<Poll, NodeError> {
        Ok(Poll::Done)
    }
    /// End of stream: flush what is buffered, close files.
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        Ok(())
    }
}

/// One received message.
pub struct Input<'a> {
    /// The input port it arrived on.
    pub port: &'a str,
    /// Schema name the sender declared (for `any` ports).
    pub schema: &'a str,
    pub bytes: &'a [u8],
}

impl Input<'_> {
    /// Decode as `T`, refusing a payload of another schema.
    pub fn decode<T: Message>(&self) -> Result<T, NodeError> {
        if self.schema != T::SCHEMA.name {
            return Err(NodeError::new(format!(
                "input `{}` carries `{}`, not `{}`",
                self.port,
                self.schema,
                T::SCHEMA.name
            )));
        }
        schemas::decode(self.bytes)
            .map_err(|e| NodeError::new(format!("input `{}`: {e}", self.port)))
    }
}

/// Emits messages on the node's output ports.
pub struct Output<'a> {
    pub(crate) sink: &'a OutputSink,
    pub(crate) ports: &'a [Port],
}

impl Output<'_> {
    /// Encode and send `msg` on output `port`.
    pub fn send<T: Message>(&mut self, port: &str, msg: &T) -> Result<(), NodeError> {
        let index = self.index(port)?;
        let declared = self.ports[index].schema;
        if declared != T::SCHEMA {
            return Err(NodeError::new(format!(
                "output `{port}` is declared {declared} but the node sent {}",
                T::SCHEMA
            )));
        }
        // Zero-copy where the host offers it (a shared-memory link): encode straight into
        // the buffer the receiver maps, instead of into a Vec the host then copies.
        if self.sink.reserve.is_some() {
            let len = schemas::encoded_len(msg)?;
            if let Some(buf) = self.reserve(index, len) {
                schemas::encode_into(msg, buf)?;
                return self.commit(index);
            }
        }
        let bytes = schemas::encode(msg)?;
        self.emit(index, &bytes)
    }

    /// Send an already-encoded payload.
    pub fn send_bytes(&mut self, port: &str, bytes: &[u8]) -> Result<(), NodeError> {
        let index = self.index(port)?;
        if let Some(buf) = self.reserve(index, bytes.len()) {
            buf.copy_from_slice(bytes);
            return self.commit(index);
        }
        self.emit(index, bytes)
    }

    /// The host's zero-copy buffer of exactly `len` bytes for output `index`, if it has one.
    fn reserve(&mut self, index: usize, len: usize) -> Option<&mut [u8]> {
        let reserve = self.sink.reserve?;
        // SAFETY: the sink is valid for this call (see `emit`); a non-null pointer is a
        // writable buffer of `len` bytes until `commit` or the end of the call, and
        // `&mut self` keeps this `Output` from reserving again meanwhile.
        let ptr = unsafe { reserve(self.sink.ctx, index as u32, len) };
        (!ptr.is_null() && len > 0).then(|| unsafe { std::slice::from_raw_parts_mut(ptr, len) })
    }

    fn commit(&mut self, index: usize) -> Result<(), NodeError> {
        // A host that offers `reserve` offers `commit` (ABI 3); refuse rather than lose it.
        let status = match self.sink.commit {
            // SAFETY: as in `reserve`.
            Some(commit) => unsafe { commit(self.sink.ctx, index as u32) },
            None => abi::STATUS_ERROR,
        };
        self.status(index, status)
    }

    fn index(&self, port: &str) -> Result<usize, NodeError> {
        self.ports
            .iter()
            .position(|p| p.name == port)
            .ok_or_else(|| {
                let names: Vec<_> = self.ports.iter().map(|p| p.name).collect();
                NodeError::new(format!(
                    "no output port `{port}` (declared: {})",
                    names.join(", ")
                ))
            })
    }

    fn emit(&mut self, index: usize, bytes: &[u8]) -> Result<(), NodeError> {
        // SAFETY: the host guarantees `sink` is valid for the duration of the call that
        // handed us this `Output`, and copies the payload before returning.
        let status =
            unsafe { (self.sink.emit)(self.sink.ctx, index as u32, bytes.as_ptr(), bytes.len()) };
        self.status(index, status)
    }

    fn status(&self, index: usize, status: i32) -> Result<(), NodeError> {
        if status == STATUS_OK {
            Ok(())
        } else {
            Err(NodeError::new(format!(
                "runtime refused output on `{}`",
                self.ports[index].name
            )))
        }
    }
}
