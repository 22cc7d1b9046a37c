//! Integration tests of the screen.
mod screen;
