//! One writer per results file: an exclusive OS advisory lock (`flock`) on a lock file beside
//! it, held for as long as the file is open for writing.
//!
//! The lock is on a separate `.<name>.lock` file because the results file itself is replaced
//! by a rename when it is first written, and does not exist yet when the lock must be taken.
//! The kernel drops the lock when its holder exits, however it exits (kill -9 included), so a
//! lock is never stale. The holder removes the lock file before it lets go; one left by a
//! killed process is simply locked again by the next writer.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// A held lock on a results file; released when dropped or when the process ends.
#[derive(Debug)]
pub struct FileLock {
    path: PathBuf,
    _file: File,
}

/// Attempts at a lock file that its holder removed between our open and our lock.
const RETRIES: usize = 10;

/// What every lock file rotordrop writes begins with: a file at the lock's name that holds
/// anything else is someone else's, and is neither truncated nor removed.
const HOLDER_PREFIX: &str = "rotordrop pid ";

/// The lock file that guards `path`: `.<name>.lock` in the same directory.
pub fn lock_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "results".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.lock"))
}

impl FileLock {
    /// Takes the lock on `path` without waiting: if another process holds it, the error names
    /// the file and the holder (its PID and host, as it wrote them into the lock file).
    pub fn acquire(path: &Path) -> Result<FileLock> {
        let lock = lock_path(path);
        let io = |source: std::io::Error| match path.parent() {
            Some(dir) if source.kind() == std::io::ErrorKind::NotFound && !dir.exists() => {
                Error::Refused {
                    path: path.to_path_buf(),
                    reason: format!("its directory `{}` does not exist", dir.display()),
                }
            }
            // The results file is what the user named: the lock beside it is rotordrop's.
            _ => Error::Refused {
                path: path.to_path_buf(),
                reason: format!(
                    "cannot be written: its lock file `{}` beside it cannot be used ({source})",
                    lock.display()
                ),
            },
        };
        for _ in 0..RETRIES {
            // Not through a link, and not blocking on a FIFO: what is at the name is looked at
            // before a byte of it is changed.
            let mut file = OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK)
                .open(&lock)
                .map_err(|e| match e.raw_os_error() {
                    Some(libc::ELOOP) => not_a_lock(&lock, "is a symbolic link"),
                    _ => io(e),
                })?;
            let kind = file.metadata().map_err(io)?.file_type();
            if let Some(what) = super::special_kind(kind) {
                return Err(not_a_lock(&lock, &format!("is {what}")));
            }
            match file.try_lock() {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => {
                    let mut holder = String::new();
                    // The holder writes its name just after locking: it may not be there yet.
                    let _ = file.read_to_string(&mut holder);
                    let holder = holder.trim();
                    return Err(Error::Locked {
                        path: path.to_path_buf(),
                        holder: if holder.is_empty() {
                            "another process".to_string()
                        } else {
                            holder.to_string()
                        },
                    });
                }
                Err(TryLockError::Error(source)) => return Err(io(source)),
            }
            // A holder that finished removed the file we opened: lock the one now at the path.
            if !same_file(&file, &lock) {
                continue;
            }
            let mut held = String::new();
            file.read_to_string(&mut held).map_err(io)?;
            if !held.is_empty() && !held.starts_with(HOLDER_PREFIX) {
                return Err(not_a_lock(
                    &lock,
                    "holds something other than a rotordrop lock",
                ));
            }
            let holder = format!("{HOLDER_PREFIX}{} on {}\n", std::process::id(), host_name());
            file.set_len(0)
                .and_then(|()| file.rewind())
                .and_then(|()| file.write_all(holder.as_bytes()))
                .and_then(|()| file.flush())
                .map_err(io)?;
            return Ok(FileLock {
                path: lock,
                _file: file,
            });
        }
        Err(io(std::io::Error::other(
            "the lock file keeps being replaced by other processes",
        )))
    }
}

impl Drop for FileLock {
    fn drop(&mut self) {
        // Removed while still locked, so that no process can lock this file in between; a
        // failure only leaves the file behind, which the next writer reuses.
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Refuses the name of a lock file that something else already has, leaving it as it is.
fn not_a_lock(lock: &Path, what: &str) -> Error {
    Error::Refused {
        path: lock.to_path_buf(),
        reason: format!(
            "{what}, not a rotordrop lock file; rotordrop keeps the one-writer lock of an output \
             under this name: remove or rename it, or choose another output name"
        ),
    }
}

/// Whether `file` is still the file at `path` (same device and inode).
fn same_file(file: &File, path: &Path) -> bool {
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => super::same_identity(&a, &b),
        _ => false,
    }
}

/// This machine's name, so that a holder on a shared file system can be found.
fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "this host".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_naming_file_and_holder_until_the_first_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sweep.csv");
        let first = FileLock::acquire(&path).unwrap();
        // flock conflicts between open file descriptions, so one process stands in for two.
        let err = FileLock::acquire(&path).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        let message = err.to_string();
        assert!(message.contains(&path.display().to_string()), "{message}");
        assert!(
            message.contains(&format!("pid {}", std::process::id())),
            "{message}"
        );
        drop(first);
        assert!(!lock_path(&path).exists(), "a released lock leaves no file");
        let _again = FileLock::acquire(&path).unwrap();
        assert!(lock_path(&path).exists());
    }

    #[test]
    fn a_file_of_someone_else_at_the_lock_name_is_refused_and_left_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sweep.csv");
        std::fs::write(lock_path(&path), "my notes\n").unwrap();
        let err = FileLock::acquire(&path).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(
            err.to_string().contains("not a rotordrop lock file"),
            "{err}"
        );
        assert_eq!(
            std::fs::read_to_string(lock_path(&path)).unwrap(),
            "my notes\n"
        );

        let notes = dir.path().join("notes.txt");
        std::fs::write(&notes, "keep me\n").unwrap();
        let other = dir.path().join("other.csv");
        std::os::unix::fs::symlink(&notes, lock_path(&other)).unwrap();
        let err = FileLock::acquire(&other).unwrap_err();
        assert!(err.to_string().contains("symbolic link"), "{err}");
        assert_eq!(std::fs::read_to_string(&notes).unwrap(), "keep me\n");
        assert!(std::fs::symlink_metadata(lock_path(&other))
            .unwrap()
            .file_type()
            .is_symlink());
    }
}
