//! Config checks shared by the tests of evaluator sinks ([`crate::evaluator`]).

use crate::Node;
use crate::evaluator::{EvalSink, Scorer};

/// Asserts that `S::validate` refuses each `(json, key)` config with an error that starts
/// with `key`, and that the sink cannot be built from it either (as the runtime builds it:
/// [`Node::checked`]).
pub fn assert_config_errors<S: Scorer>(cases: &[(&str, &str)]) {
    super::assert_errors_start_with(cases, |json| {
        let parse =
            || serde_json::from_str::<S::Config>(json).unwrap_or_else(|e| panic!("{json}: {e}"));
        assert!(
            EvalSink::<S>::checked(parse()).is_err(),
            "{json}: the sink was built"
        );
        S::validate(&parse())
    });
}
