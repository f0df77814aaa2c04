//! Timestamps, column indexes and the sensor block of TI CSV exports.
