//! Integration tests of the partial-correlation method.

mod known_answer;
mod open_loop;
