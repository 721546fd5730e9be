//! Integration tests of rotorsid-multibody (one binary; modules by topic).

mod common;
mod beam;
mod file;
mod forms;
mod time;
