//! JSON lines over a byte stream (TCP or standard input/output): a reader thread that cuts
//! lines of at most `MAX_LINE_BYTES`, and a writer.

use crate::error::{CliError, CliResult};
use crossbeam_channel::{Receiver, Sender};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::SocketAddr;
use stewart_climb::protocol::MAX_LINE_BYTES;
use stewart_formats::text::quote;

/// What the reader saw.
#[derive(Debug)]
pub enum Incoming {
    /// One line, without its end.
    Line(String),
    /// A line longer than the limit (discarded up to its end).
    Oversized,
    /// The stream ended.
    Eof,
    /// The stream failed.
    Failed(String),
}

/// Reads `r` line by line on a thread of its own; a thread that cannot be started (the
/// system's limit of threads or of memory) is an error of the run (exit code 1).
pub fn spawn_reader<R: Read + Send + 'static>(r: R) -> CliResult<Receiver<Incoming>> {
    let (tx, rx) = crossbeam_channel::bounded(1024);
    std::thread::Builder::new()
        .name("wire-reader".into())
        .spawn(move || read_lines(r, &tx))
        .map_err(|e| CliError::compute(format!("cannot start the thread reading the link: {e}")))?;
    Ok(rx)
}

/// Checks `--connect`'s `HOST:PORT`: a host name, an IPv4 address or an IPv6 address in
/// brackets, and a port 1..65535. A malformed address is bad input naming the flag and
/// the value; a well-formed one that cannot be resolved or connected to is left to the
/// connection (exit code 1).
pub fn check_connect_address(flag: &str, value: &str) -> CliResult<()> {
    let bad = || {
        CliError::input(format!(
            "{flag} = {} must be HOST:PORT (a host name, an IPv4 address or an IPv6 address in brackets, and a port 1..65535)",
            quote(value)
        ))
    };
    if let Ok(a) = value.parse::<SocketAddr>() {
        return if a.port() == 0 { Err(bad()) } else { Ok(()) };
    }
    let (host, port) = value.rsplit_once(':').ok_or_else(bad)?;
    match port.parse::<u16>() {
        Ok(p) if p > 0 && port.bytes().all(|b| b.is_ascii_digit()) => {}
        _ => return Err(bad()),
    }
    if is_host_name(host) {
        Ok(())
    } else {
        Err(bad())
    }
}

/// `--listen`'s `IP:PORT`: an IPv4 address or an IPv6 address in brackets, and a port
/// 0..65535 (0 picks a free one). Anything else is bad input naming the flag and value.
pub fn parse_listen_address(flag: &str, value: &str) -> CliResult<SocketAddr> {
    value.parse::<SocketAddr>().map_err(|_| {
        CliError::input(format!(
            "{flag} = {} must be IP:PORT (an IPv4 address or an IPv6 address in brackets, and a port 0..65535; 0 picks a free one)",
            quote(value)
        ))
    })
}

/// A host name of RFC 1123: dot-separated labels of 1–63 letters, digits and hyphens,
/// no label starting or ending with a hyphen, at most 253 characters, the last label not
/// all digits (`1.2.3` is no name, and no IPv4 address either). One final dot is allowed.
fn is_host_name(host: &str) -> bool {
    let name = host.strip_suffix('.').unwrap_or(host);
    if name.is_empty() || name.len() > 253 {
        return false;
    }
    let label_ok = |l: &str| {
        (1..=63).contains(&l.len())
            && l.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-')
            && !l.starts_with('-')
            && !l.ends_with('-')
    };
    name.split('.').all(label_ok)
        && !name
            .rsplit('.')
            .next()
            .is_some_and(|l| l.bytes().all(|b| b.is_ascii_digit()))
}

fn read_lines<R: Read>(r: R, tx: &Sender<Incoming>) {
    let mut r = BufReader::new(r);
    let mut buf = Vec::with_capacity(4096);
    loop {
        buf.clear();
        let got = (&mut r)
            .take(MAX_LINE_BYTES as u64 + 1)
            .read_until(b'\n', &mut buf);
        let msg = match got {
            Err(e) => Incoming::Failed(e.to_string()),
            Ok(0) => Incoming::Eof,
            Ok(_) if buf.last() != Some(&b'\n') && buf.len() > MAX_LINE_BYTES => {
                // Skip the rest of the line.
                let mut rest = Vec::new();
                loop {
                    rest.clear();
                    match (&mut r).take(1 << 16).read_until(b'\n', &mut rest) {
                        Ok(0) | Err(_) => break,
                        Ok(_) if rest.last() == Some(&b'\n') => break,
                        Ok(_) => {}
                    }
                }
                Incoming::Oversized
            }
            Ok(_) => {
                while matches!(buf.last(), Some(b'\n' | b'\r')) {
                    buf.pop();
                }
                match String::from_utf8(std::mem::take(&mut buf)) {
                    Ok(s) => Incoming::Line(s),
                    Err(_) => Incoming::Line(String::from("\u{fffd}")),
                }
            }
        };
        let end = matches!(msg, Incoming::Eof | Incoming::Failed(_));
        if tx.send(msg).is_err() || end {
            return;
        }
    }
}

/// Writes one message as a line and flushes.
pub fn send_line<T: serde::Serialize>(w: &mut dyn Write, msg: &T) -> std::io::Result<()> {
    let mut line = serde_json::to_vec(msg).map_err(std::io::Error::other)?;
    line.push(b'\n');
    w.write_all(&line)?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn connect_addresses_well_formed_and_not() {
        for ok in [
            "127.0.0.1:7000",
            "[::1]:7000",
            "localhost:1",
            "robot-1.example.org:65535",
            "example.org.:80",
            "nonsense:80",
        ] {
            assert!(check_connect_address("--connect", ok).is_ok(), "{ok}");
        }
        for bad in [
            "nonsense",
            "",
            ":80",
            "localhost:",
            "localhost:0",
            "localhost:65536",
            "localhost:+80",
            "localhost:-1",
            "::1:80",
            "[::1]",
            "1.2.3:80",
            "256.1.1.1:80",
            "-host:80",
            "host-:80",
            "a..b:80",
            "a b:80",
            "127.0.0.1:0",
            "host/x:80",
        ] {
            let e = check_connect_address("--connect", bad).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{bad}");
            assert!(e.to_string().starts_with("--connect = \""), "{e}");
        }
        let long = format!("{}:80", "a".repeat(64));
        assert!(check_connect_address("--connect", &long).is_err());
    }

    #[test]
    fn listen_addresses_are_ip_and_port() {
        assert_eq!(
            parse_listen_address("--listen", "127.0.0.1:0")
                .unwrap()
                .port(),
            0
        );
        assert!(parse_listen_address("--listen", "[::1]:9").is_ok());
        for bad in [
            "nonsense",
            "localhost:80",
            "127.0.0.1",
            "127.0.0.1:99999",
            "",
        ] {
            let e = parse_listen_address("--listen", bad).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{bad}");
            assert!(e.to_string().starts_with("--listen = \""), "{e}");
        }
    }
}
