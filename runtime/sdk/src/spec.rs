//! [`node_spec!`](crate::node_spec): a node kind's declaration (config type, kind, description,
//! ports, config docs) in one invocation inside its `impl Node for …` block.

/// Writes the declaring items of an `impl Node for …` block: `type Config`, `KIND`,
/// `DESCRIPTION`, `inputs()`, `outputs()` and `config_docs()`. Use it as the first item
/// of the block; the node's own functions (`validate`, `new`, `on_input`, …) follow it.
///
/// ```
/// use runtime_sdk::prelude::*;
///
/// #[derive(Default, serde::Serialize, serde::Deserialize)]
/// #[serde(default, deny_unknown_fields)]
/// struct Config { gain: f32 }
///
/// const DOCS: &[(&str, &str)] = &[("gain", "factor on every point's power")];
///
/// struct Scale { gain: f32 }
///
/// impl Node for Scale {
///     node_spec!(config: Config, kind: "scale", description: "multiplies the power",
///         inputs: [Port::of::<PointCloud>("in")], outputs: [Port::of::<PointCloud>("out")],
///         docs: DOCS);
///     fn new(config: Config) -> Result<Self, NodeError> { Ok(Scale { gain: config.gain }) }
///     fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
///         let mut cloud: PointCloud = input.decode()?;
///         for p in &mut cloud.points { p.power *= self.gain; }
///         out.send("out", &cloud)
///     }
/// }
///
/// assert_eq!(Scale::KIND, "scale");
/// assert_eq!(Scale::DESCRIPTION, "multiplies the power");
/// assert_eq!(Scale::inputs()[0].name, "in");
/// assert_eq!(Scale::outputs()[0].schema, PointCloud::SCHEMA);
/// assert_eq!(Scale::config_docs(), DOCS);
/// ```
///
/// The invocation above is the same as writing the items out (the long form, which
/// still works, and is what to write for ports computed at run time):
///
/// ```ignore
/// type Config = Config;
/// const KIND: &'static str = "scale";
/// const DESCRIPTION: &'static str = "multiplies the power";
/// fn inputs() -> Vec<Port> { vec![Port::of::<PointCloud>("in")] }
/// fn outputs() -> Vec<Port> { vec![Port::of::<PointCloud>("out")] }
/// fn config_docs() -> Vec<(&'static str, &'static str)> { DOCS.to_vec() }
/// ```
///
/// The keys, in any order, each at most once:
///
/// | key | item | value |
/// | --- | --- | --- |
/// | `config` | `type Config` | a type |
/// | `kind` | `const KIND` | a `&'static str` |
/// | `description` | `const DESCRIPTION` | a `&'static str` |
/// | `inputs`, `outputs` | `fn inputs()`, `fn outputs()` | a list `[port, …]`, or an expression giving a `Vec<Port>` (or a slice or array of them) |
/// | `docs` | `fn config_docs()` | a list `[("key", "doc"), …]`, or an expression giving a `Vec`, slice or array of such pairs |
/// | `validate` | `fn validate(config)` | the name of the config's own check method (`validate: check` calls `config.check()`), returning `Result<(), String>` or `Result<(), NodeError>` |
///
/// A key left out keeps the trait's default (no description, no ports, no docs);
/// `config` and `kind` have none, so the compiler asks for them. The same keys declare a
/// [`Clusterer`](crate::clusterer::Clusterer) or a [`Scorer`](crate::evaluator::Scorer)
/// (no `inputs`/`outputs` there: their node skeleton owns the ports).
#[macro_export]
macro_rules! node_spec {
    () => {};
    (config: $config:ty $(, $($rest:tt)*)?) => {
        type Config = $config;
        $crate::node_spec!($($($rest)*)?);
    };
    (kind: $kind:expr $(, $($rest:tt)*)?) => {
        const KIND: &'static str = $kind;
        $crate::node_spec!($($($rest)*)?);
    };
    (description: $description:expr $(, $($rest:tt)*)?) => {
        const DESCRIPTION: &'static str = $description;
        $crate::node_spec!($($($rest)*)?);
    };
    (inputs: $ports:expr $(, $($rest:tt)*)?) => {
        fn inputs() -> ::std::vec::Vec<$crate::Port> {
            ::std::vec::Vec::from($ports)
        }
        $crate::node_spec!($($($rest)*)?);
    };
    (outputs: $ports:expr $(, $($rest:tt)*)?) => {
        fn outputs() -> ::std::vec::Vec<$crate::Port> {
            ::std::vec::Vec::from($ports)
        }
        $crate::node_spec!($($($rest)*)?);
    };
    (validate: $method:ident $(, $($rest:tt)*)?) => {
        fn validate(config: &Self::Config) -> ::std::result::Result<(), $crate::NodeError> {
            $crate::spec::Checked::checked(config.$method())
        }
        $crate::node_spec!($($($rest)*)?);
    };
    (docs: $docs:expr $(, $($rest:tt)*)?) => {
        fn config_docs() -> ::std::vec::Vec<(&'static str, &'static str)> {
            ::std::vec::Vec::from($docs)
        }
        $crate::node_spec!($($($rest)*)?);
    };
    ($key:ident : $($rest:tt)*) => {
        ::std::compile_error!(::std::concat!(
            "node_spec!: no key `", ::std::stringify!($key),
            "` (keys: config, kind, description, inputs, outputs, docs, validate)"
        ));
    };
}

/// What a config's own check returns, as `validate` must (for [`node_spec!`](crate::node_spec)'s
/// `validate:` key): a message or a [`NodeError`](crate::NodeError), the same text either way.
pub trait Checked {
    fn checked(self) -> Result<(), crate::NodeError>;
}

impl Checked for Result<(), String> {
    fn checked(self) -> Result<(), crate::NodeError> {
        self.map_err(crate::NodeError)
    }
}

impl Checked for Result<(), crate::NodeError> {
    fn checked(self) -> Self {
        self
    }
}

#[cfg(test)]
mod tests {
    use crate::prelude::*;

    #[derive(Default, serde::Serialize, serde::Deserialize)]
    struct Gain {
        gain: f32,
    }

    impl Gain {
        fn message(&self) -> Result<(), String> {
            crate::checks::positive("gain", self.gain)
        }
        fn node_error(&self) -> Result<(), NodeError> {
            self.message().map_err(NodeError)
        }
    }

    struct ByMessage;
    impl Node for ByMessage {
        node_spec!(config: Gain, kind: "by-message", validate: message);
        fn new(_: Gain) -> Result<Self, NodeError> {
            Ok(ByMessage)
        }
    }

    struct ByNodeError;
    impl Node for ByNodeError {
        node_spec!(config: Gain, kind: "by-node-error", validate: node_error);
        fn new(_: Gain) -> Result<Self, NodeError> {
            Ok(ByNodeError)
        }
    }

    #[test]
    fn validate_calls_the_named_check_whatever_its_error_type() {
        let (good, bad) = (Gain { gain: 2.0 }, Gain { gain: -1.0 });
        let want = "config.gain: must be finite and > 0 (got -1)";
        assert_eq!(ByMessage::validate(&good), Ok(()));
        assert_eq!(ByMessage::validate(&bad), Err(NodeError::new(want)));
        assert_eq!(ByNodeError::validate(&good), Ok(()));
        assert_eq!(ByNodeError::validate(&bad), Err(NodeError::new(want)));
        // What the ABI's create calls: the check runs before `new`.
        assert!(ByMessage::checked(bad).is_err());
    }
}
