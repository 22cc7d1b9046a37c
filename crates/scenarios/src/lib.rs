//! scenarios (being built).
