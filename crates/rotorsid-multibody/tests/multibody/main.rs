//! Integration tests of rotorsid-multibody (one binary; modules by topic).

mod beam;
mod common;
mod file;
mod forms;
mod ident;
mod time;
