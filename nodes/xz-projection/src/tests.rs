//! Unit tests.
mod dataset;
mod projection;
