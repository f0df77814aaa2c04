//! The node SDK: everything a node author needs, and nothing of the runtime or of Zenoh.
//!
//! A node is a struct implementing [`Node`]; one [`export_nodes!`] line per library
//! declares its node kinds to the runtime:
//!
//! ```
//! use runtime_sdk::prelude::*;
//!
//! #[derive(Default, serde::Serialize, serde::Deserialize)]
//! #[serde(default, deny_unknown_fields)]
//! struct Config { gain: f32 }
//!
//! struct Scale { gain: f32 }
//!
//! impl Node for Scale {
//!     node_spec!(config: Config, kind: "scale",
//!         inputs: [Port::of::<PointCloud>("in")], outputs: [Port::of::<PointCloud>("out")]);
//!     fn new(config: Config) -> Result<Self, NodeError> { Ok(Scale { gain: config.gain }) }
//!     fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
//!         let mut cloud: PointCloud = input.decode()?;
//!         for p in &mut cloud.points { p.power *= self.gain; }
//!         out.send("out", &cloud)
//!     }
//! }
//!
//! export_nodes!(Scale);
//! ```
//!
//! [`node_spec!`] writes the declaring items (`type Config`, `KIND`, `DESCRIPTION`, the
//! ports, the config docs); writing them out by hand is equivalent.
//!
//! The C ABI itself (what crosses the library boundary) is in [`abi`]; the glue that turns a
//! `Node` into that table is in [`export`]. Authors normally touch neither.

pub mod abi;
pub mod add_up;
pub mod checks;
pub mod clusterer;
pub mod dataset;
pub mod evaluator;
pub mod export;
pub mod geometry;
pub mod join;
pub mod labels;
pub mod layout;
pub mod listen;
pub mod log;
pub mod names;
mod node;
#[cfg(feature = "progress")]
pub mod progress;
mod report;
pub mod scene;
pub mod sensor;
pub mod spec;
pub mod tally;
pub mod testing;
pub mod truth;

pub use node::{Input, Node, NodeError, Output, Poll, Port};
pub use report::{create_parent_dirs, write_json_report};
pub use schemas;
/// Log with `tracing::{error, warn, info, debug}!`: the lines reach the runtime's log,
/// attributed to the node (see [`log`]).
pub use tracing;

/// Version of this SDK, recorded in every plugin declaration (informational; the ABI
/// version is what the runtime checks).
pub const SDK_VERSION: &str = env!("CARGO_PKG_VERSION");

pub mod prelude {
    pub use crate::{Input, Node, NodeError, Output, Poll, Port, export_nodes, node_spec};
    pub use schemas::{self, *};
}

/// Declares the node kinds of this library. Use once per `cdylib`.
///
/// The entry point is exported as `runtime_plugin_declaration_<crate name>` (the runtime
/// derives the name from the library file, `lib<crate name>.so`), so node crates also
/// link into one executable (tests, benches, examples) without clashing symbols.
#[macro_export]
macro_rules! export_nodes {
    ($($node:ty),+ $(,)?) => {
        /// The plugin entry point the runtime looks up.
        #[unsafe(export_name = concat!("runtime_plugin_declaration_", env!("CARGO_CRATE_NAME")))]
        pub extern "C" fn runtime_plugin_declaration() -> *const $crate::abi::PluginDecl {
            static DECL: ::std::sync::OnceLock<$crate::export::Declaration> = ::std::sync::OnceLock::new();
            $crate::log::own_crate(env!("CARGO_CRATE_NAME"));
            match ::std::panic::catch_unwind(|| {
                DECL.get_or_init(|| $crate::export::Declaration::new(vec![$($crate::export::kind::<$node>()),+]))
                    .as_ptr()
            }) {
                Ok(ptr) => ptr,
                Err(_) => ::std::ptr::null(),
            }
        }
    };
}

#[cfg(test)]
mod tests;
