//! Writing results so that a run never leaves output that is corrupt, mixed or looks
//! complete when it is not.
//!
//! * Every file is written to a temporary sibling `.NAME.XXXXXX.partial`, unique to the
//!   run and created exclusively (never through a symlink), then renamed into place once
//!   it is whole ([`AtomicFile`]). SIGINT, SIGTERM and SIGHUP remove the temporary files of
//!   the run before the process ends ([`install_signal_cleanup`]).
//! * An existing `--out` target is replaced only if it is a regular file: a symlink, FIFO,
//!   device or directory there is refused (bad input), so nothing is written through a
//!   link or onto a device.
//! * A run that writes a directory of files (`climb --out DIR`, `suspension --out DIR`)
//!   holds an exclusive lock on the directory for the whole run ([`prepare_dir`]), removes
//!   the files of an earlier run first and writes its `summary.json` last, so a directory
//!   with a `summary.json` holds the outputs of one run, and one without it is unfinished.
//! * A failed write (a full disk, a closed descriptor) is an output error: exit code 74.

use crate::error::{CliError, CliResult};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files of this run not yet renamed into place, removed on a signal.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Starts a thread that, on SIGINT, SIGTERM or SIGHUP, removes the run's temporary files
/// and then ends the process as the signal's default action would (so the parent sees
/// "killed by signal"). Holding the registry's lock while it does so, it cannot race a
/// rename into place. SIGKILL cannot be caught: a run killed by it leaves its hidden
/// `.NAME.XXXXXX.partial` files, which nothing reads and which may be deleted.
pub fn install_signal_cleanup() {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
            return;
        };
        let _ = std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    let files = pending();
                    for f in files.iter() {
                        let _ = fs::remove_file(f);
                    }
                    let _ = signal_hook::low_level::emulate_default_handler(sig);
                    std::process::exit(128 + sig);
                }
            });
    }
}

/// Refuses to replace `path` unless it is absent or a regular file; `what` names it in
/// messages (`--out`, `out/summary.json`).
pub fn check_replaceable(path: &Path) -> CliResult<()> {
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_file() => Ok(()),
        Ok(m) => Err(CliError::input(format!(
            "{}: is {}; refusing to replace it (give the path of a regular file or of none)",
            path.display(),
            kind_of(&m.file_type())
        ))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(CliError::output(format!(
            "cannot write {}: {e}",
            path.display()
        ))),
    }
}

fn kind_of(t: &fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// Outputs of one run must name different files: `outputs` pairs an option with its path.
pub fn check_distinct(outputs: &[(&str, &Path)]) -> CliResult<()> {
    let keys: Vec<PathBuf> = outputs.iter().map(|(_, p)| normalized(p)).collect();
    for i in 0..outputs.len() {
        for j in 0..i {
            if keys[i] == keys[j] {
                return Err(CliError::input(format!(
                    "{} and {} name the same file {}; give each output its own",
                    outputs[j].0,
                    outputs[i].0,
                    outputs[i].1.display()
                )));
            }
        }
    }
    Ok(())
}

/// `p` with its directory resolved (when it exists), for comparing output paths.
fn normalized(p: &Path) -> PathBuf {
    let name = p.file_name().map(|n| n.to_os_string());
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match (fs::canonicalize(&parent), name) {
        (Ok(d), Some(n)) => d.join(n),
        _ => p.to_path_buf(),
    }
}

/// Takes an exclusive advisory lock (`flock`) on `file` without waiting: `WouldBlock` if
/// another process holds it. The lock ends when the file is closed.
fn lock_exclusive(file: &fs::File) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::io::AsRawFd;
        // SAFETY: flock on a descriptor this function borrows for the call's duration.
        let rc = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
        if rc != 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    #[cfg(not(unix))]
    let _ = file;
    Ok(())
}

/// An output directory held for the whole run: the lock is released when it is dropped.
pub struct DirLock {
    _dir: fs::File,
}

/// Creates the output directory `dir`, when a run has one, (and its parents; `dir` itself
/// may not be a symbolic link, as no output file may), takes an exclusive lock on it
/// (another run writing the same directory is refused with exit code 74), and removes the
/// files of an earlier run (`names`) so that a failing run cannot leave an old,
/// complete-looking summary behind.
pub fn prepare_dir(dir: Option<&Path>, names: &[&str]) -> CliResult<Option<DirLock>> {
    let Some(dir) = dir else {
        return Ok(None);
    };
    match fs::symlink_metadata(dir) {
        // As for files: never through a link, whatever it points to.
        Ok(m) if m.file_type().is_symlink() => {
            let target = fs::read_link(dir)
                .map(|t| format!(" (to {})", t.display()))
                .unwrap_or_default();
            return Err(CliError::input(format!(
                "--out {}: is a symbolic link{target}; give the directory itself",
                dir.display()
            )));
        }
        Ok(m) if !m.is_dir() => {
            return Err(CliError::input(format!(
                "--out {}: exists and is not a directory",
                dir.display()
            )))
        }
        _ => {}
    }
    fs::create_dir_all(dir).map_err(|e| {
        CliError::output(format!(
            "cannot create output directory {}: {e}",
            dir.display()
        ))
    })?;
    let handle = fs::File::open(dir).map_err(|e| {
        CliError::output(format!(
            "cannot open output directory {}: {e}",
            dir.display()
        ))
    })?;
    lock_exclusive(&handle).map_err(|e| {
        if e.kind() == std::io::ErrorKind::WouldBlock {
            CliError::output(format!(
                "output directory {} is in use by another run; wait for it to end or choose another --out",
                dir.display()
            ))
        } else {
            CliError::output(format!(
                "cannot lock output directory {}: {e}",
                dir.display()
            ))
        }
    })?;
    for name in names {
        let p = dir.join(name);
        check_replaceable(&p)?;
        match fs::remove_file(&p) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => {
                return Err(CliError::output(format!(
                    "cannot remove stale {}: {e}",
                    p.display()
                )))
            }
        }
    }
    Ok(Some(DirLock { _dir: handle }))
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, then a rename
/// ([`AtomicFile`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult<()> {
    let mut f = AtomicFile::create(path)?;
    f.writer().write_all(bytes).map_err(|e| f.error(e))?;
    f.commit()
}

/// A file written piece by piece to a temporary sibling and renamed into place by
/// [`AtomicFile::commit`]; dropped uncommitted (an error on the way), it is removed.
pub struct AtomicFile {
    path: PathBuf,
    tmp_path: PathBuf,
    writer: Option<std::io::BufWriter<Writeback>>,
}

/// Bytes after which the written part of a file is handed to the disk without waiting.
const WRITEBACK_BYTES: u64 = 1 << 20;

/// Bytes after which a thread of the file's own makes what is written so far durable
/// (`fdatasync`) while the writing goes on (on Linux).
const DURABLE_BYTES: u64 = 2 << 20;

/// The temporary file under [`AtomicFile`]'s buffer.
///
/// Every [`WRITEBACK_BYTES`] it starts the disk writing what it holds so far
/// (`sync_file_range(SYNC_FILE_RANGE_WRITE)` on Linux, which does not wait), and on Linux
/// every [`DURABLE_BYTES`] it asks its [`Syncer`] to make the file durable so far: a disk
/// whose own cache must be emptied at each sync (the virtual disks of cloud machines) then
/// does that work while the file is being computed, not all of it in the sync before the
/// rename. For a large output the writing overlaps the computing instead of following it.
struct Writeback {
    file: tempfile::NamedTempFile,
    written: u64,
    started: u64,
    /// `written` at the last request for a sync.
    synced: u64,
    /// Started at the first [`DURABLE_BYTES`]: small files never have one.
    syncer: Option<Syncer>,
}

/// A thread that syncs the file's data (`File::sync_data`, on its own descriptor of the
/// same open file) each time it is woken; it ends at the first error, which the next
/// write or the commit reports. The two descriptors share one open file, whose sync
/// error is reported once: an error the thread saw would not be seen again by the final
/// sync, so every path to the rename goes through [`Writeback::finish`]. A file dropped
/// uncommitted does not wait for its thread, which ends after at most the sync it is
/// doing and one more, on the removed file.
struct Syncer {
    wake: std::sync::mpsc::SyncSender<()>,
    thread: std::thread::JoinHandle<std::io::Result<()>>,
}

impl Writeback {
    fn start_writeback(&mut self) {
        #[cfg(target_os = "linux")]
        {
            use std::os::unix::io::AsRawFd;
            // SAFETY: a call on a descriptor this struct owns, over a byte range of it;
            // failure only means that the final sync does all of the work.
            unsafe {
                libc::sync_file_range(
                    self.file.as_file().as_raw_fd(),
                    self.started as libc::off64_t,
                    (self.written - self.started) as libc::off64_t,
                    libc::SYNC_FILE_RANGE_WRITE,
                );
            }
        }
        self.started = self.written;
    }

    /// Wakes the syncer (started on the first call). A request while a sync is still
    /// waiting to start is dropped: that sync will cover these bytes too. The error of
    /// a sync that failed, once the thread has ended on it.
    fn request_sync(&mut self) -> std::io::Result<()> {
        self.synced = self.written;
        if self.syncer.is_none() {
            // Without a second descriptor or a thread the final sync does all of the work.
            let Ok(file) = self.file.as_file().try_clone() else {
                return Ok(());
            };
            let (wake, woken) = std::sync::mpsc::sync_channel::<()>(1);
            let spawned = std::thread::Builder::new()
                .name("sync".into())
                .spawn(move || {
                    for () in woken {
                        file.sync_data()?;
                    }
                    Ok(())
                });
            let Ok(thread) = spawned else {
                return Ok(());
            };
            self.syncer = Some(Syncer { wake, thread });
        }
        let Some(s) = &self.syncer else {
            return Ok(());
        };
        match s.wake.try_send(()) {
            // Full: a sync is pending and will cover these bytes.
            Ok(()) | Err(std::sync::mpsc::TrySendError::Full(())) => Ok(()),
            // The thread ended on an error: report it now rather than at the commit.
            Err(std::sync::mpsc::TrySendError::Disconnected(())) => self.stop_syncer(),
        }
    }

    /// Stops the syncer, if any, after the sync it is doing; the error of any of its
    /// syncs.
    fn stop_syncer(&mut self) -> std::io::Result<()> {
        let Some(Syncer { wake, thread }) = self.syncer.take() else {
            return Ok(());
        };
        drop(wake);
        thread
            .join()
            .map_err(|_| std::io::Error::other("the thread syncing the file panicked"))?
    }

    /// Stops the syncer (after the sync it is doing) and returns the file, or the error
    /// of any of its syncs.
    fn finish(mut self) -> std::io::Result<tempfile::NamedTempFile> {
        self.stop_syncer()?;
        Ok(self.file)
    }
}

impl Write for Writeback {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        if self.written - self.started >= WRITEBACK_BYTES {
            self.start_writeback();
        }
        // Linux only: elsewhere a data sync may be a full flush of the device (macOS's
        // `F_FULLFSYNC`), too dear to repeat every few megabytes.
        if cfg!(target_os = "linux") && self.written - self.synced >= DURABLE_BYTES {
            self.request_sync()?;
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl AtomicFile {
    /// Starts writing `path`: refuses a target that is not a regular file, then creates a
    /// temporary sibling with a unique name, exclusively (an existing name, symlinks
    /// included, is never opened).
    pub fn create(path: &Path) -> CliResult<Self> {
        check_replaceable(path)?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| {
                CliError::input(format!("{}: not a file name to write", path.display()))
            })?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut registry = pending();
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".partial");
        // The mode of any new file (0666 less the umask), not the temporary file's 0600:
        // the output is renamed into place and stays readable as the user's files are.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
        let tmp = builder
            .tempfile_in(dir)
            .map_err(|e| CliError::output(format!("cannot write {}: {e}", path.display())))?;
        let tmp_path = tmp.path().to_path_buf();
        registry.push(tmp_path.clone());
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp_path,
            writer: Some(std::io::BufWriter::with_capacity(
                1 << 16,
                Writeback {
                    file: tmp,
                    written: 0,
                    started: 0,
                    synced: 0,
                    syncer: None,
                },
            )),
        })
    }

    /// The buffered writer of the temporary file.
    pub fn writer(&mut self) -> &mut impl Write {
        self.writer.as_mut().expect("present until commit")
    }

    /// The output error of a failed write to this file.
    pub fn error(&self, e: std::io::Error) -> CliError {
        CliError::output(format!("cannot write {}: {e}", self.path.display()))
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(mut self) -> CliResult<()> {
        let w = self.writer.take().expect("present until commit");
        let tmp = w
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(Writeback::finish)
            .and_then(|t| t.as_file().sync_all().map(|()| t))
            .map_err(|e| self.error(e))?;
        // The rename happens under the registry's lock: a signal's clean-up either runs
        // before it (and removes the whole temporary file) or after it (nothing to remove).
        let mut registry = pending();
        check_replaceable(&self.path)?;
        let renamed = tmp.persist(&self.path);
        registry.retain(|p| p != &self.tmp_path);
        renamed.map(|_| ()).map_err(|e| self.error(e.error))
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(w) = self.writer.take() {
            let mut registry = pending();
            registry.retain(|p| p != &self.tmp_path);
            // Dropping the temporary file removes it.
            drop(w.into_parts());
        }
    }
}

/// Set before `main` when the process was started with its standard output closed
/// (`stewart fk ... >&-`).
static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Notes whether descriptor 1 is closed. This must run before the standard library's
/// start-up, which opens `/dev/null` on a closed descriptor 0, 1 or 2 (so that no file the
/// run opens takes its number) and leaves no trace of having done so; hence a constructor
/// in `.init_array`, which the loader runs before the runtime. (Elsewhere than on Linux a
/// closed standard output reads as `/dev/null`.)
#[cfg(any(target_os = "linux", target_os = "android"))]
extern "C" fn note_closed_stdout() {
    // SAFETY: F_GETFD on a descriptor number only queries it; -1 means EBADF here.
    if unsafe { libc::fcntl(1, libc::F_GETFD) } == -1 {
        STDOUT_CLOSED.store(true, std::sync::atomic::Ordering::Relaxed);
    }
}

#[cfg(any(target_os = "linux", target_os = "android"))]
#[used]
#[link_section = ".init_array"]
static NOTE_CLOSED_STDOUT: extern "C" fn() = note_closed_stdout;

/// Standard output, locked, refusing every write (`EBADF`) when it was closed at
/// start-up (the standard library takes a write to a closed standard output as a
/// success: `EBADF` is ignored).
pub struct Stdout(std::io::StdoutLock<'static>);

/// Standard output for printing results: see [`Stdout`]. Its errors become output
/// errors (exit code 74) through [`stdout_error`].
pub fn stdout() -> Stdout {
    Stdout(std::io::stdout().lock())
}

fn closed_stdout() -> std::io::Result<()> {
    if STDOUT_CLOSED.load(std::sync::atomic::Ordering::Relaxed) {
        #[cfg(unix)]
        return Err(std::io::Error::from_raw_os_error(libc::EBADF));
        #[cfg(not(unix))]
        return Err(std::io::Error::other("standard output is closed"));
    }
    Ok(())
}

impl Write for Stdout {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        closed_stdout()?;
        self.0.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        closed_stdout()?;
        self.0.write_all(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        closed_stdout()?;
        self.0.flush()
    }
}

/// Writes `text` to standard output and flushes it. A failed or short write (a full disk
/// behind a redirection, a closed descriptor) is an output error (exit code 74); a closed
/// pipe ends the process quietly through SIGPIPE before an error can be seen.
pub fn print(text: &str) -> CliResult<()> {
    let mut out = stdout();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(stdout_error)
}

/// Flushes whatever is still buffered for standard output at the end of a run; an output
/// error if that fails. (Closed at start-up and never written to, it is no error.)
pub fn flush_stdout() -> CliResult<()> {
    std::io::stdout().flush().map_err(stdout_error)
}

/// The error of a failed write to standard output.
pub fn stdout_error(e: std::io::Error) -> CliError {
    CliError::output(format!("cannot write to standard output: {e}"))
}

/// Serializes `value` as pretty JSON followed by a newline.
pub fn json_string<T: serde::Serialize>(value: &T) -> CliResult<String> {
    serde_json::to_string_pretty(value)
        .map(|mut s| {
            s.push('\n');
            s
        })
        .map_err(|e| CliError::compute(format!("cannot serialize JSON: {e}")))
}

/// Writes `value` as pretty JSON (see [`json_string`]) to `path` atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> CliResult<()> {
    write_atomic(path, json_string(value)?.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `len` bytes that differ from one position to the next, so that a lost, doubled or
    /// misplaced piece shows.
    fn pattern(len: usize) -> Vec<u8> {
        (0..len).map(|i| (i * 7 + i / 251) as u8).collect()
    }

    fn names_in(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_file_written_in_pieces_of_every_size_is_whole_and_only_at_commit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.bin");
        let data = pattern((7 << 20) + 123);
        let mut f = AtomicFile::create(&path).unwrap();
        // Pieces of every size, from one byte to more than the 64 KiB buffer; 7 MiB in
        // all, past several writeback and sync steps (1 and 2 MiB).
        let sizes = [1, 7, 4096, 65_537, (1 << 20) + 3, 333];
        let (mut at, mut k) = (0, 0);
        while at < data.len() {
            let n = sizes[k % sizes.len()].min(data.len() - at);
            f.writer().write_all(&data[at..at + n]).unwrap();
            at += n;
            k += 1;
        }
        assert!(!path.exists(), "not in place before the commit");
        f.commit().unwrap();
        assert!(fs::read(&path).unwrap() == data, "the bytes, in order");
        assert_eq!(names_in(dir.path()), ["out.bin"]);
    }

    #[test]
    fn a_file_past_the_sync_step_starts_its_sync_thread_and_is_whole() {
        let dir = tempfile::tempdir().unwrap();
        let data = pattern(2 * DURABLE_BYTES as usize + 4321);
        let started = |f: &AtomicFile| f.writer.as_ref().unwrap().get_ref().syncer.is_some();
        let path = dir.path().join("out.bin");
        let mut f = AtomicFile::create(&path).unwrap();
        let (head, tail) = data.split_at(DURABLE_BYTES as usize - 1);
        f.writer().write_all(head).unwrap();
        assert!(!started(&f), "no thread below the step");
        f.writer().write_all(tail).unwrap();
        assert_eq!(
            started(&f),
            cfg!(target_os = "linux"),
            "a thread past the step"
        );
        f.commit().unwrap();
        assert!(fs::read(&path).unwrap() == data, "the bytes, in order");
        // Dropped with its thread running, the file leaves nothing behind.
        let mut f = AtomicFile::create(&dir.path().join("dropped.bin")).unwrap();
        f.writer().write_all(&data).unwrap();
        assert_eq!(started(&f), cfg!(target_os = "linux"));
        drop(f);
        assert_eq!(names_in(dir.path()), ["out.bin"]);
    }

    #[test]
    fn small_files_and_an_empty_file_are_written_whole() {
        let dir = tempfile::tempdir().unwrap();
        for len in [0, 1, 65_535, 65_536, 65_537] {
            let path = dir.path().join(format!("f{len}"));
            let data = pattern(len);
            write_atomic(&path, &data).unwrap();
            assert!(fs::read(&path).unwrap() == data, "{len} bytes");
        }
    }

    #[test]
    fn a_file_dropped_after_megabytes_were_written_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.bin");
        let mut f = AtomicFile::create(&path).unwrap();
        f.writer().write_all(&pattern((9 << 20) + 5)).unwrap();
        drop(f);
        assert!(names_in(dir.path()).is_empty());
    }
}
