//! mpc (being built).
