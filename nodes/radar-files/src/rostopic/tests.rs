//! The rostopic echo reader on small texts.
