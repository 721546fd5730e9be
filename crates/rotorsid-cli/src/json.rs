//! JSON documents: every document the commands write is a typed
//! `#[derive(Serialize)]` struct, turned into text here in one way
//! (pretty-printed, two-space indent) and written by capture's atomic writer.
//!
//! Field order is declaration order; documents whose keys were alphabetical
//! when they were built as `serde_json::Value` maps declare their fields in
//! that order, so their files stay byte for byte what they were.

use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

/// The pretty-printed text of a document, without a trailing newline.
pub fn to_text<T: Serialize + ?Sized>(doc: &T) -> Result<String> {
    serde_json::to_string_pretty(doc).context("serializing a JSON document")
}

/// Write a document to `path` atomically, its text followed by one newline.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, doc: &T) -> Result<()> {
    let text = to_text(doc)? + "\n";
    rotorsid_capture::write_atomic(path, text.as_bytes())?;
    Ok(())
}
