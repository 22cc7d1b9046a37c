//! causality (being built).
