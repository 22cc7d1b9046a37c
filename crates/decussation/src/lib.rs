//! decussation (being built).
