//! Delimited text (the structure CSV, the sections CSV) read with the `csv`
//! crate: quoted fields, CRLF or LF line ends, cells trimmed (also around
//! their quotes), `#` comment lines and blank lines skipped, each record
//! with its 1-based line number.

use crate::Error;

/// One data record of a delimited file: its 1-based line and its cells
/// (trimmed, quotes removed).
pub(crate) struct Row {
    /// 1-based line where the record starts.
    pub line: usize,
    /// The cells.
    pub cells: csv::StringRecord,
}

/// The records of `text` (a leading UTF-8 byte-order mark dropped). A
/// comment line (first non-blank character `#`) and a blank line are
/// skipped. Records may have any number
/// of cells: the caller checks the count against its header. `file` names
/// the file in errors.
pub(crate) fn rows(text: &str, file: &str) -> Result<Vec<Row>, Error> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // A comment or blank line becomes a record of two empty cells (dropped
    // below): the reader skips no line, so the byte offset of every record
    // is where the file has it.
    let mut kept = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let body = line.trim_end_matches(['\n', '\r']);
        if body.trim().is_empty() || body.trim_start().starts_with('#') {
            kept.push(',');
            kept.push_str(&line[body.len()..]);
        } else {
            kept.push_str(line);
        }
    }
    // the reader's record offset may sit on the line end before the record
    // (with CRLF it ends a record at `\r` and skips the `\n` later)
    let bytes = kept.as_bytes();
    let line_at = |byte: u64| {
        let mut end = (byte as usize).min(bytes.len());
        while end < bytes.len() && matches!(bytes[end], b'\r' | b'\n') {
            end += 1;
        }
        1 + bytes[..end].iter().filter(|&&b| b == b'\n').count()
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(kept.as_bytes());
    let mut out = Vec::new();
    for record in reader.records() {
        let cells = record.map_err(|e| Error::Parse {
            file: file.to_string(),
            line: e.position().map_or(1, |p| line_at(p.byte())),
            field: "row".into(),
            rule: e.to_string(),
        })?;
        if cells.iter().all(str::is_empty) {
            continue;
        }
        let line = cells.position().map_or(1, |p| line_at(p.byte()));
        // a quoted cell with blanks around its quotes (` "x" `), which the
        // reader keeps verbatim (a quote opens a field only as its first
        // character)
        let cells = cells
            .iter()
            .map(|c| {
                c.strip_prefix('"')
                    .and_then(|c| c.strip_suffix('"'))
                    .map_or(c, str::trim)
            })
            .collect();
        out.push(Row { line, cells });
    }
    Ok(out)
}
