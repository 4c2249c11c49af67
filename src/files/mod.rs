//! Every file rotordrop opens, by one set of rules (`docs/files.md`, "Files and safety").
//!
//! Inputs are read only from regular files, opened without blocking and read up to a size
//! limit, so that a FIFO or a device is refused instead of hanging or exhausting memory.
//! Outputs are looked at (`lstat`) before anything is written: a symbolic link is followed to
//! the file it names, which is written in its place; anything that is not a regular file (a
//! device, a FIFO, a directory) is refused; an existing file is replaced only if it already
//! holds output of the kind about to be written, so that rotordrop never overwrites a file it
//! did not write. Each output is written by one process at a time: the lock is on the file
//! the path resolves to and on the file itself, so that two names of one file (a link, a
//! hard link) are one file to the lock.

mod lock;

pub use lock::{lock_path, FileLock};

use std::fs::{File, FileType, OpenOptions};
use std::io::{BufWriter, ErrorKind, Read, Write};
use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// Largest problem file read, in bytes: far above any real problem, far below what a read of a
/// never-ending file would exhaust.
pub const PROBLEM_LIMIT_BYTES: u64 = 16 << 20;

/// Largest results file or evaluation log read, in bytes: a million cases of a few kB each.
pub const RESULTS_LIMIT_BYTES: u64 = 16 << 30;

/// Symbolic links followed from one output path before it is taken to loop.
const MAX_LINKS: usize = 40;

/// Temporary names tried beside an output before giving up.
const TEMP_ATTEMPTS: u32 = 100;

/// What a file that is not a regular file is, in words; `None` for a regular file.
fn special_kind(kind: FileType) -> Option<&'static str> {
    if kind.is_file() {
        None
    } else if kind.is_dir() {
        Some("a directory")
    } else if kind.is_fifo() {
        Some("a FIFO (named pipe)")
    } else if kind.is_char_device() {
        Some("a character device")
    } else if kind.is_block_device() {
        Some("a block device")
    } else if kind.is_socket() {
        Some("a socket")
    } else if kind.is_symlink() {
        Some("a symbolic link")
    } else {
        Some("not a regular file")
    }
}

fn refused(path: &Path, reason: impl Into<String>) -> Error {
    Error::Refused {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// An I/O error, or, when a part of `path` is a file where a directory must be, a message
/// naming that part.
fn path_error(path: &Path, source: std::io::Error) -> Error {
    if source.kind() == ErrorKind::NotADirectory {
        let not_dir = path
            .ancestors()
            .skip(1)
            .filter(|a| !a.as_os_str().is_empty())
            .find(|a| std::fs::metadata(a).is_ok_and(|m| !m.is_dir()));
        if let Some(part) = not_dir {
            return refused(
                path,
                format!(
                    "`{}` is a file, not a directory, so nothing can be written under it",
                    part.display()
                ),
            );
        }
    }
    io_error(path)(source)
}

/// Opens `path` to read without blocking, refusing anything but a regular file before a byte
/// is read (a FIFO would otherwise block the open until a writer comes).
fn open_regular(path: &Path) -> Result<File> {
    let metadata = std::fs::metadata(path).map_err(|e| path_error(path, e))?;
    if let Some(kind) = special_kind(metadata.file_type()) {
        return Err(refused(
            path,
            format!("is {kind}, not a regular file; rotordrop reads only regular files"),
        ));
    }
    let file = OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| path_error(path, e))?;
    // The path may have been replaced between the look and the open.
    let opened = file.metadata().map_err(io_error(path))?;
    if let Some(kind) = special_kind(opened.file_type()) {
        return Err(refused(
            path,
            format!("is {kind}, not a regular file; rotordrop reads only regular files"),
        ));
    }
    Ok(file)
}

/// The whole of the regular file `path`, refused if it holds more than `limit` bytes.
pub fn read(path: &Path, limit: u64) -> Result<Vec<u8>> {
    read_limited(&open_regular(path)?, path, limit)
}

/// What the open regular file `file` holds from where it stands, refused if more than `limit`
/// bytes: a file whose size says so is refused before a byte is read, so that a large (or
/// sparse) file cannot fill memory first; the read itself stops at the limit, for a file
/// that grows meanwhile.
fn read_limited(file: &File, path: &Path, limit: u64) -> Result<Vec<u8>> {
    let too_large = || {
        refused(
            path,
            format!("holds more than {limit} bytes, the most rotordrop reads from such a file"),
        )
    };
    if file.metadata().map_err(io_error(path))?.len() > limit {
        return Err(too_large());
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io_error(path))?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    Ok(bytes)
}

/// The regular file `path` as UTF-8 text, refused if it holds more than `limit` bytes.
pub fn read_text(path: &Path, limit: u64) -> Result<String> {
    String::from_utf8(read(path, limit)?).map_err(|e| Error::Parse {
        origin: path.display().to_string(),
        message: format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })
}

/// The file that writing `path` writes: `path` itself, or the file at the end of its symbolic
/// links. Refuses a path that is (or leads to) anything but a regular file or nothing, and one
/// under a file that is not a directory.
pub fn output_target(path: &Path) -> Result<PathBuf> {
    let mut target = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&target) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&target).map_err(io_error(&target))?;
                target = match target.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            Ok(m) if m.is_file() => return Ok(target),
            Ok(m) => {
                let kind = special_kind(m.file_type()).unwrap_or("not a regular file");
                let through = if target == path {
                    String::new()
                } else {
                    format!(" (through its link to `{}`)", target.display())
                };
                return Err(refused(
                    path,
                    format!(
                        "is {kind}{through}; rotordrop writes only regular files and never \
                         replaces anything else: give a file name"
                    ),
                ));
            }
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(target),
            Err(e) => return Err(path_error(&target, e)),
        }
    }
    Err(refused(
        path,
        format!("more than {MAX_LINKS} symbolic links deep (a loop of links?)"),
    ))
}

/// Whether `a` and `b` both exist and are one file (same device and inode, through their
/// links): two names, a symbolic link or a hard link of one file are the same file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(a), Ok(b)) => same_identity(&a, &b),
        _ => false,
    }
}

/// Whether two looks at files saw one file: the same device and inode.
fn same_identity(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

/// Creates the directory `dir` and its parents, with a clear message when a part of it is a
/// file.
pub fn create_dir(dir: &Path) -> Result<()> {
    if is_dir_or_missing(dir)? {
        return Ok(());
    }
    std::fs::create_dir_all(dir).map_err(|e| path_error(dir, e))
}

/// Whether `dir` is an existing directory (`true`) or nothing yet (`false`); refuses a file,
/// and a path under a file.
pub fn is_dir_or_missing(dir: &Path) -> Result<bool> {
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(true),
        Ok(_) => Err(refused(
            dir,
            "is a file, not a directory: give a directory, or remove the file",
        )),
        Err(e) if e.kind() == ErrorKind::NotFound => Ok(false),
        Err(e) => Err(path_error(dir, e)),
    }
}

/// Takes the one-writer lock on an existing regular file itself, so that another name of the
/// same file (a hard link) meets it too.
fn lock_inode(file: &File, path: &Path) -> Result<()> {
    match file.try_lock() {
        Ok(()) => Ok(()),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::Locked {
            path: path.to_path_buf(),
            holder: "another process, through another name of this file".to_string(),
        }),
        Err(std::fs::TryLockError::Error(source)) => Err(io_error(path)(source)),
    }
}

/// An output file held open by this process alone: created if missing, never truncated on
/// open, appended to.
#[derive(Debug)]
pub struct Exclusive {
    path: PathBuf,
    file: File,
    _lock: FileLock,
}

impl Exclusive {
    /// Opens `path` (through its links) to read and append, holding its lock; refuses a
    /// device, FIFO or directory, and a file another process writes.
    pub fn open(path: &Path) -> Result<Exclusive> {
        let target = output_target(path)?;
        let lock = FileLock::acquire(&target)?;
        let file = OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .custom_flags(libc::O_NONBLOCK | libc::O_NOFOLLOW)
            .open(&target)
            .map_err(|e| path_error(&target, e))?;
        let metadata = file.metadata().map_err(io_error(&target))?;
        if let Some(kind) = special_kind(metadata.file_type()) {
            return Err(refused(path, format!("is {kind}, not a regular file")));
        }
        lock_inode(&file, path)?;
        Ok(Exclusive {
            path: target,
            file,
            _lock: lock,
        })
    }

    /// The file written (the end of the links of the path it was opened by).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The open file.
    pub fn file(&mut self) -> &mut File {
        &mut self.file
    }

    /// Everything the file holds, refused if more than `limit` bytes.
    pub fn read_all(&mut self, limit: u64) -> Result<Vec<u8>> {
        read_limited(&self.file, &self.path, limit)
    }

    /// The open file and the lock that must be held while it is written.
    pub fn into_parts(self) -> (File, FileLock) {
        (self.file, self._lock)
    }
}

/// What an output replaced by [`replace`] is: the kind of file named in messages, and the
/// bytes every file of that kind that rotordrop writes begins with.
#[derive(Debug, Clone, Copy)]
pub struct Kind {
    /// The kind of file, in words ("a trace CSV").
    pub name: &'static str,
    /// What each such file begins with.
    pub begins_with: &'static str,
}

/// Writes `path` (through its links) in one step, as [`Replacement`] does.
pub fn replace(
    path: &Path,
    kind: Kind,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    Replacement::begin(path, kind)?.commit(write)
}

/// An output about to be replaced in one step: its contents go to a new file beside it, which
/// is then renamed over it, so that readers see the old file or the new one. An existing file
/// is replaced only if it is empty or of its [`Kind`]. The lock is held from
/// [`Replacement::begin`] to the end of [`Replacement::commit`], so that what is read in
/// between (the inputs of a merge) cannot change under another writer.
#[derive(Debug)]
pub struct Replacement {
    target: PathBuf,
    _existing: Option<File>,
    _lock: FileLock,
}

impl Replacement {
    /// Resolves `path`, takes its lock and checks that it may be replaced.
    pub fn begin(path: &Path, kind: Kind) -> Result<Replacement> {
        let target = output_target(path)?;
        let lock = FileLock::acquire(&target)?;
        let existing = match OpenOptions::new()
            .read(true)
            .custom_flags(libc::O_NONBLOCK | libc::O_NOFOLLOW)
            .open(&target)
        {
            Ok(file) => Some(check_replaceable(file, path, &target, kind)?),
            Err(e) if e.kind() == ErrorKind::NotFound => None,
            Err(e) => return Err(path_error(&target, e)),
        };
        Ok(Replacement {
            target,
            _existing: existing,
            _lock: lock,
        })
    }

    /// Writes the new contents with `write` and puts them in place, with the permissions of
    /// the file they replace (a trace kept private stays private).
    pub fn commit(self, write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
        let (temp, file) = create_beside(&self.target)?;
        let kept = match &self._existing {
            Some(old) => old
                .metadata()
                .and_then(|m| file.set_permissions(m.permissions())),
            None => Ok(()),
        };
        let mut out = BufWriter::new(file);
        let written = kept
            .and_then(|()| write(&mut out))
            .and_then(|()| out.flush())
            .and_then(|()| out.get_ref().sync_all())
            .map_err(io_error(&temp))
            .and_then(|()| std::fs::rename(&temp, &self.target).map_err(io_error(&self.target)));
        if written.is_err() {
            // The temporary is this run's own (created new): removing it touches nothing else.
            let _ = std::fs::remove_file(&temp);
        }
        written
    }
}

/// Refuses to replace an existing output that is not a regular file of `kind`, and takes the
/// lock on it, which the returned file holds.
fn check_replaceable(file: File, path: &Path, target: &Path, kind: Kind) -> Result<File> {
    let metadata = file.metadata().map_err(io_error(target))?;
    if let Some(what) = special_kind(metadata.file_type()) {
        return Err(refused(path, format!("is {what}, not a regular file")));
    }
    lock_inode(&file, path)?;
    let mut head = Vec::new();
    (&file)
        .take(kind.begins_with.len() as u64)
        .read_to_end(&mut head)
        .map_err(io_error(target))?;
    if !head.is_empty() && head != kind.begins_with.as_bytes() {
        return Err(refused(
            path,
            format!(
                "exists and is not {} (it does not begin with {:?}); rotordrop replaces only \
                 files it wrote: remove it or choose another name",
                kind.name, kind.begins_with
            ),
        ));
    }
    Ok(file)
}

/// A new file beside `target`, under a name no other file has (created exclusively), so that
/// no unrelated file is overwritten or removed.
fn create_beside(target: &Path) -> Result<(PathBuf, File)> {
    let name = target
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let pid = std::process::id();
    for attempt in 0..TEMP_ATTEMPTS {
        let temp = target.with_file_name(format!(".{name}.{pid}-{attempt}.partial"));
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(file) => return Ok((temp, file)),
            Err(e) if e.kind() == ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(path_error(&temp, e)),
        }
    }
    Err(refused(
        target,
        format!("{TEMP_ATTEMPTS} temporary names beside it are all taken"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRACE: Kind = Kind {
        name: "a test file",
        begins_with: "ours,",
    };

    #[test]
    fn a_fifo_and_a_device_are_refused_without_blocking_or_reading() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("p.toml");
        let status = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(status.success());
        let err = read(&fifo, 10).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("FIFO"), "{err}");
        let err = read(Path::new("/dev/zero"), 10).unwrap_err();
        assert!(err.to_string().contains("character device"), "{err}");
    }

    #[test]
    fn a_file_over_the_limit_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big");
        std::fs::write(&path, [b'x'; 11]).unwrap();
        assert_eq!(read(&path, 11).unwrap().len(), 11);
        let err = read(&path, 10).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("more than 10 bytes"), "{err}");
        // A sparse file far larger than memory is refused by its size, before it is read.
        let sparse = dir.path().join("sparse");
        File::create(&sparse).unwrap().set_len(1 << 40).unwrap();
        let err = read(&sparse, RESULTS_LIMIT_BYTES).unwrap_err();
        assert!(err.to_string().contains("more than"), "{err}");
    }

    #[test]
    fn replace_writes_through_a_link_to_its_target_and_keeps_the_link() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.csv");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink("target.csv", &link).unwrap();
        replace(&link, TRACE, |out| out.write_all(b"ours,1\n")).unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "ours,1\n");
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(leftovers.len(), 2, "no temporary is left behind");
    }

    #[test]
    fn replace_refuses_a_file_that_is_not_its_kind_and_leaves_it_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let notes = dir.path().join("notes.txt");
        std::fs::write(&notes, "my notes\n").unwrap();
        let err = replace(&notes, TRACE, |out| out.write_all(b"ours,1\n")).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("not a test file"), "{err}");
        assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes\n");
    }

    #[test]
    fn replace_leaves_an_unrelated_partial_file_alone() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("t.csv");
        let partial = dir.path().join("t.csv.partial");
        std::fs::write(&partial, "keep me").unwrap();
        replace(&out, TRACE, |o| o.write_all(b"ours,2\n")).unwrap();
        assert_eq!(std::fs::read_to_string(&partial).unwrap(), "keep me");
    }

    #[test]
    fn a_replaced_file_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("t.csv");
        std::fs::write(&out, "ours,1\n").unwrap();
        std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o600)).unwrap();
        replace(&out, TRACE, |o| o.write_all(b"ours,2\n")).unwrap();
        let mode = std::fs::metadata(&out).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o600);
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "ours,2\n");
    }

    #[test]
    fn a_hard_link_of_a_held_file_is_the_same_file_to_the_lock() {
        let dir = tempfile::tempdir().unwrap();
        let one = dir.path().join("one.csv");
        let two = dir.path().join("two.csv");
        let _held = Exclusive::open(&one).unwrap();
        std::fs::hard_link(&one, &two).unwrap();
        let err = Exclusive::open(&two).unwrap_err();
        assert!(matches!(err, Error::Locked { .. }), "{err}");
        let err = replace(&two, TRACE, |o| o.write_all(b"ours,3\n")).unwrap_err();
        assert!(matches!(err, Error::Locked { .. }), "{err}");
    }

    #[test]
    fn a_symbolic_link_of_a_held_file_is_the_same_file_to_the_lock() {
        let dir = tempfile::tempdir().unwrap();
        let one = dir.path().join("one.csv");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&one, &link).unwrap();
        let _held = Exclusive::open(&one).unwrap();
        let err = Exclusive::open(&link).unwrap_err();
        assert!(matches!(err, Error::Locked { .. }), "{err}");
    }

    #[test]
    fn a_path_under_a_file_is_named_in_the_message() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("f");
        std::fs::write(&file, "").unwrap();
        let err = replace(&file.join("x.csv"), TRACE, |o| o.write_all(b"ours")).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(
            err.to_string().contains("is a file, not a directory"),
            "{err}"
        );
        let err = create_dir(&file.join("sub")).unwrap_err();
        assert!(
            err.to_string().contains("is a file, not a directory"),
            "{err}"
        );
    }
}
