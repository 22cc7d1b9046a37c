//! Integration tests of `mpm-estimate`: recovery of known channels in open and
//! closed loop, interval coverage over seeds, and the ill-posed cases.

mod closed_loop;
mod ill_posed;
mod joint;
mod open_loop;
mod support;
