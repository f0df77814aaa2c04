//! The real recordings in ../shared/data/radar-real through their sources.
