//! Bounded input: capped reads and quoted excerpts for messages.
//!
//! Every reader of the project refuses a file larger than its format's cap before it
//! allocates for the whole file, and every message that quotes input quotes at most
//! [`QUOTE_CHARS`] characters of it.

use std::fmt::Write as _;
use std::io::Read;
use std::path::Path;

/// The most characters of input a message quotes; longer input is cut with `…`.
pub const QUOTE_CHARS: usize = 40;

/// `s` quoted for a message: Rust string escapes, at most [`QUOTE_CHARS`] characters of
/// it, and `…(N chars)` after a cut.
///
/// ```
/// use stewart_formats::text::quote;
/// assert_eq!(quote("a\tb"), "\"a\\tb\"");
/// let long = "k".repeat(10_000_000);
/// assert_eq!(quote(&long), format!("\"{}\"…(10000000 chars)", "k".repeat(40)));
/// ```
pub fn quote(s: &str) -> String {
    let mut chars = s.char_indices();
    let cut = chars.nth(QUOTE_CHARS).map(|(i, _)| i);
    match cut {
        None => format!("{s:?}"),
        Some(i) => {
            let mut out = format!("{:?}", &s[..i]);
            let _ = write!(out, "…({} chars)", s.chars().count());
            out
        }
    }
}

/// Why a capped read failed.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file, as given.
        path: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file is larger than its format allows.
    #[error("{path}: larger than the {limit}-byte limit of {what}")]
    TooLarge {
        /// The file, as given.
        path: String,
        /// The cap, bytes.
        limit: u64,
        /// The format, in words (`a geometry file`).
        what: &'static str,
    },
    /// The path names a FIFO, a device, a socket or a directory, not a regular file.
    #[error("{path}: not a regular file ({kind}); give the file itself")]
    NotRegular {
        /// The file, as given.
        path: String,
        /// What it is, in words (`a FIFO`).
        kind: &'static str,
    },
    /// The file is not UTF-8 text.
    #[error("{path}: not UTF-8 text (byte {offset})")]
    NotUtf8 {
        /// The file, as given.
        path: String,
        /// Offset of the first invalid byte.
        offset: usize,
    },
}

/// Reads at most `limit` bytes of `reader`; more is [`ReadError::TooLarge`], found as soon
/// as byte `limit + 1` arrives (the rest is not read).
pub fn read_capped(
    mut reader: impl Read,
    limit: u64,
    path: &str,
    what: &'static str,
) -> Result<Vec<u8>, ReadError> {
    let mut buf = Vec::new();
    (&mut reader)
        .take(limit.saturating_add(1))
        .read_to_end(&mut buf)
        .map_err(|source| ReadError::Io {
            path: path.to_string(),
            source,
        })?;
    if buf.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            path: path.to_string(),
            limit,
            what,
        });
    }
    Ok(buf)
}

/// Reads a UTF-8 text file of at most `limit` bytes.
pub fn read_text_capped(path: &Path, limit: u64, what: &'static str) -> Result<String, ReadError> {
    let name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|source| ReadError::Io {
        path: name.clone(),
        source,
    })?;
    let bytes = read_capped(file, limit, &name, what)?;
    String::from_utf8(bytes).map_err(|e| ReadError::NotUtf8 {
        path: name,
        offset: e.utf8_error().valid_up_to(),
    })
}

/// Reads a regular UTF-8 text file of at most `limit` bytes, as [`read_text_capped`]; a
/// FIFO, a device, a socket or a directory (also through a symbolic link) is
/// [`ReadError::NotRegular`], refused before it is opened (a FIFO would block, a device
/// never end).
pub fn read_regular_text_capped(
    path: &Path,
    limit: u64,
    what: &'static str,
) -> Result<String, ReadError> {
    let meta = std::fs::metadata(path).map_err(|source| ReadError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let t = meta.file_type();
    if !t.is_file() {
        return Err(ReadError::NotRegular {
            path: path.display().to_string(),
            kind: file_kind(&t),
        });
    }
    read_text_capped(path, limit, what)
}

fn file_kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "a special file"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quote_keeps_short_input_and_cuts_long_input_on_a_char_boundary() {
        assert_eq!(quote(""), "\"\"");
        assert_eq!(quote(&"é".repeat(40)), format!("{:?}", "é".repeat(40)));
        let q = quote(&"é".repeat(41));
        assert_eq!(q, format!("{:?}…(41 chars)", "é".repeat(40)));
    }

    #[test]
    fn capped_read_stops_after_the_limit() {
        let data = vec![b'a'; 1000];
        assert_eq!(
            read_capped(&data[..], 1000, "f", "a test").unwrap().len(),
            1000
        );
        let e = read_capped(&data[..], 999, "f", "a test").unwrap_err();
        assert_eq!(e.to_string(), "f: larger than the 999-byte limit of a test");
        // An endless reader ends at the cap + 1.
        let e = read_capped(std::io::repeat(b'x'), 10, "zero", "a test").unwrap_err();
        assert!(matches!(e, ReadError::TooLarge { limit: 10, .. }));
    }

    #[cfg(unix)]
    #[test]
    fn a_device_or_a_directory_is_not_read() {
        let e = read_regular_text_capped(Path::new("/dev/zero"), 10, "a test").unwrap_err();
        assert_eq!(
            e.to_string(),
            "/dev/zero: not a regular file (a device); give the file itself"
        );
        let dir = tempfile::tempdir().unwrap();
        let e = read_regular_text_capped(dir.path(), 10, "a test").unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::NotRegular {
                    kind: "a directory",
                    ..
                }
            ),
            "{e}"
        );
        let p = dir.path().join("f.txt");
        std::fs::write(&p, "abc").unwrap();
        assert_eq!(read_regular_text_capped(&p, 10, "a test").unwrap(), "abc");
    }

    #[test]
    fn non_utf8_is_named_with_its_offset() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("g.toml");
        std::fs::write(&p, b"ab\xffc").unwrap();
        let e = read_text_capped(&p, 100, "a test").unwrap_err();
        assert!(e.to_string().ends_with("not UTF-8 text (byte 2)"), "{e}");
    }
}
