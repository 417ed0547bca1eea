//! Reading a scene file: whole (within the input limit), or parsed as JSON as it streams in.
//!
//! A JSON scene is parsed straight from the file through a buffer ([`json_file`]), so the text
//! is never held whole beside its tree; the tree (`io/json`) is what stays, and it is smaller than
//! the text. Errors read as if the text had been held: the size limit before anything is parsed
//! and again for a file that grows while it is read, a UTF-8 byte-order mark skipped, then any
//! invalid UTF-8 (the first bad byte of the file, wherever the parser stopped), then the syntax
//! error with its line and column. For the last two the file is read again whole, which only a
//! failed load pays for.

use super::json::parse::{self, F32Rule};
use super::json::Json;
use super::{Limits, LoadError};
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

const BOM: &[u8] = b"\xEF\xBB\xBF";

/// The parse buffer: large enough that reads are few, small beside any tree.
const BUFFER_BYTES: usize = 1 << 16;

/// Parses the JSON file at `path`, streaming it; `rule` picks the arrays to store as f32.
pub(super) fn json_file(path: &Path, limits: &Limits, rule: F32Rule) -> Result<Json, LoadError> {
    let io_err = |source| LoadError::Io { file: path.to_path_buf(), source };
    let (mut file, _) = open_limited(path, limits)?;
    let mut head = [0u8; 3];
    let got = read_up_to(&mut file, &mut head).map_err(io_err)?;
    let head = if head[..got] == *BOM { &[][..] } else { &head[..got] };
    // One byte past the limit tells a file that grew after its size was checked.
    let mut capped = head.chain(file).take(limits.max_input_bytes.saturating_add(1));
    let parsed = parse::from_reader(BufReader::with_capacity(BUFFER_BYTES, &mut capped), rule);
    let passed_limit = capped.limit() == 0;
    match parsed {
        Err(e) if e.is_io() => Err(io_err(e.into())),
        Err(_) => Err(failure(path, limits)),
        Ok(_) if passed_limit => Err(failure(path, limits)),
        Ok(json) => Ok(json),
    }
}

/// Parses a JSON document from its text; `file` names it in errors.
pub(super) fn json_text(text: &str, file: &Path, rule: F32Rule) -> Result<Json, LoadError> {
    // A UTF-8 byte-order mark is not JSON, but editors write one; columns count from after it.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    parse::from_str(text, rule).map_err(|e| LoadError::syntax(file, text, &e))
}

/// Parses a JSON document from the bytes of a whole file.
pub(super) fn json_bytes(bytes: Vec<u8>, file: &Path, rule: F32Rule) -> Result<Json, LoadError> {
    json_text(&utf8(bytes, file)?, file, rule)
}

/// The error of a failed streaming parse, as the whole text explains it.
fn failure(path: &Path, limits: &Limits) -> LoadError {
    let result = read_limited(path, limits).and_then(|bytes| json_bytes(bytes, path, parse::EXACT));
    match result {
        Err(e) => e,
        // The file changed under us and now parses: say so rather than load one we did not read.
        Ok(_) => LoadError::File { file: path.to_path_buf(), message: "the file changed while it was read".into() },
    }
}

fn utf8(bytes: Vec<u8>, file: &Path) -> Result<String, LoadError> {
    String::from_utf8(bytes).map_err(|e| LoadError::File {
        file: file.to_path_buf(),
        message: format!("not valid UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
    })
}

/// Opens a file whose size is within the input limit; returns it and its size.
fn open_limited(path: &Path, limits: &Limits) -> Result<(File, u64), LoadError> {
    let io_err = |source| LoadError::Io { file: path.to_path_buf(), source };
    let file = File::open(path).map_err(io_err)?;
    let len = file.metadata().map_err(io_err)?.len();
    limits.check_input_bytes(len).map_err(|message| LoadError::File { file: path.to_path_buf(), message })?;
    Ok((file, len))
}

/// Reads a whole file, refusing it (before and while reading) when it passes the input limit.
pub(super) fn read_limited(path: &Path, limits: &Limits) -> Result<Vec<u8>, LoadError> {
    let io_err = |source| LoadError::Io { file: path.to_path_buf(), source };
    let (file, len) = open_limited(path, limits)?;
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(limits.max_input_bytes.saturating_add(1)).read_to_end(&mut bytes).map_err(io_err)?;
    limits
        .check_input_bytes(bytes.len() as u64)
        .map_err(|message| LoadError::File { file: path.to_path_buf(), message })?;
    Ok(bytes)
}

/// Fills as much of `buf` as the reader has, returning how much.
fn read_up_to(reader: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match reader.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}
