//! Generic sinks: they accept any schema and decode it through the `schemas` registry.

mod jsonl;
mod summary;

pub use jsonl::{JsonlConfig, JsonlWriter};
pub use summary::{StreamSummary, SummaryConfig};

runtime_sdk::export_nodes!(jsonl::JsonlSink, summary::SummarySink);
