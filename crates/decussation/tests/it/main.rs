//! Integration tests of the decussation baseline (SPEC §5).

mod bad_input;
mod baseline;
mod caid;
mod crossing;
mod leave_one_out;
mod mqi;
mod reference;
mod support;
