//! Writing files: the one function behind every output file of denoc (the CLI's `--out`, the
//! Python bindings' writers).
//!
//! A regular file (or a new path) is written atomically: the bytes go to a temporary file in
//! the same directory, which is flushed to disk and renamed over the target, so a failure never
//! leaves a half-written or damaged file, and a reader never sees one. The temporary file takes
//! the permissions of the file it replaces (a 0600 file stays 0600).
//!
//! Anything else is not replaced: renaming over a device node would, as root, swap
//! `/dev/null` for a regular file. A character device (`/dev/null`, `/dev/stdout`, a
//! terminal) or a FIFO receives the bytes as a stream, every write checked (`/dev/full`
//! reports "No space left on device"). A block device, a socket or a directory is refused.
//! A symbolic link is followed: its final target decides which of these applies, and the
//! temporary file is made next to that target, not next to the link.

use crate::{Error, Result};
use std::fs::{self, File, Metadata, OpenOptions};
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

/// More links than this in a row is a loop (Linux's own limit is 40).
const MAX_SYMLINKS: usize = 40;

/// Why a write failed, for [`Error::Output`]'s `reason`.
type Reason = String;

/// Write `bytes` to `path`: atomically over a regular file or a new path (through a temporary
/// file in the same directory, renamed over the target; a replaced file keeps its
/// permissions), as a stream to a character device or a FIFO, through symbolic links (a
/// dangling link makes its target). See the [module documentation](self).
///
/// # Errors
/// [`Error::Output`], whose `what` is `path` as given and whose `reason` says why: a path
/// naming a directory, a block device or a socket; a missing directory; a symbolic-link loop;
/// any I/O error (the operating system's reason, e.g. "No space left on device"). Nothing is
/// left behind on failure: a file being replaced keeps its old content and no temporary file
/// remains.
///
/// ```
/// use denoc::{file, model, Error};
/// let dir = std::env::temp_dir().join(format!("denoc-file-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let robot = model::bundled("planar-2r").unwrap();
/// let path = dir.join("planar-2r.toml");
/// file::write_atomic(&path, model::toml_format::to_string(&robot).as_bytes()).unwrap();
/// let back = model::load(path.to_str().unwrap(), &Default::default()).unwrap();
/// assert_eq!(back.dof(), robot.dof());
///
/// // a folder that does not exist is not made: an error, and nothing is written
/// let missing = dir.join("no-such-folder");
/// let e = file::write_atomic(&missing.join("arm.toml"), b"x").unwrap_err();
/// assert!(matches!(e, Error::Output { .. }), "{e}");
/// assert!(e.to_string().contains("does not exist"), "{e}");
/// assert!(!missing.exists());
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write(path, bytes).map_err(|reason| Error::Output { what: path.display().to_string(), reason })
}

/// [`write_atomic`], failing with the reason only.
fn write(path: &Path, bytes: &[u8]) -> Result<(), Reason> {
    // `metadata` follows every link, the kernel's own (`/dev/stdout` → `/proc/self/fd/1` →
    // a pipe) included
    match fs::metadata(path) {
        Ok(m) => match Kind::of(&m) {
            Kind::Regular => {
                let is_link = fs::symlink_metadata(path).is_ok_and(|l| l.file_type().is_symlink());
                let target =
                    if is_link { fs::canonicalize(path).map_err(|e| e.to_string())? } else { path.to_path_buf() };
                replace(&target, Some(&m), bytes)
            }
            Kind::Stream => stream(path, bytes),
            Kind::Refused(what) => Err(format!("it is {what}; give the path of a file")),
        },
        Err(e) if e.kind() == ErrorKind::NotFound => {
            // a new file, or a link (chain) to one still to be made
            let target = dangling_target(path)?;
            replace(&target, None, bytes)
        }
        Err(e) => Err(e.to_string()),
    }
}

/// What a path already names.
enum Kind {
    /// A regular file: replaced atomically.
    Regular,
    /// A character device or a FIFO: written as a stream.
    Stream,
    /// Anything else, described for the message.
    Refused(&'static str),
}

impl Kind {
    fn of(m: &Metadata) -> Kind {
        let t = m.file_type();
        if t.is_file() {
            return Kind::Regular;
        }
        if t.is_dir() {
            return Kind::Refused("a directory");
        }
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            if t.is_char_device() || t.is_fifo() {
                return Kind::Stream;
            }
            if t.is_block_device() {
                return Kind::Refused("a block device (denoc does not write over disks)");
            }
            if t.is_socket() {
                return Kind::Refused("a socket");
            }
        }
        Kind::Refused("not a regular file")
    }
}

/// The path a missing `path` names: itself, or the end of the chain of symbolic links it
/// starts (the directories on the way need no resolving: a rename goes through them).
fn dangling_target(path: &Path) -> Result<PathBuf, Reason> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_SYMLINKS {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = fs::read_link(&p).map_err(|e| e.to_string())?;
                p = match p.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e.to_string()),
        }
    }
    Err(format!("more than {MAX_SYMLINKS} symbolic links in a row (a loop?)"))
}

/// Write a temporary file next to `target`, give it the permissions of the file it replaces
/// (or those of a new file), flush it to disk and rename it over `target`.
fn replace(target: &Path, existing: Option<&Metadata>, bytes: &[u8]) -> Result<(), Reason> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(format!("directory '{}' does not exist", dir.display()));
    }
    let mut builder = tempfile::Builder::new();
    builder.prefix(".denoc-").suffix(".tmp");
    // a new file gets the usual permissions (0666 less the umask), not the owner-only 0600 of
    // a temporary file
    #[cfg(unix)]
    if existing.is_none() {
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(|e| format!("cannot create a file in '{}': {e}", dir.display()))?;
    // on any error below the temporary file is removed when `tmp` is dropped
    tmp.write_all(bytes).map_err(|e| e.to_string())?;
    if let Some(m) = existing {
        keep_owner_and_mode(tmp.as_file(), m).map_err(|e| format!("cannot keep its permissions: {e}"))?;
    }
    tmp.as_file().sync_all().map_err(|e| e.to_string())?;
    tmp.persist(target).map_err(|e| e.error.to_string())?;
    Ok(())
}

/// Give `file` the permission bits (not set-user-id and the like) of the file it replaces, and
/// its owner and group where the process may (root may; others keep their own).
fn keep_owner_and_mode(file: &File, m: &Metadata) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{MetadataExt, PermissionsExt};
        // a user who may not give the file away keeps it: that is not an error
        let _ = std::os::unix::fs::fchown(file, Some(m.uid()), Some(m.gid()));
        file.set_permissions(fs::Permissions::from_mode(m.mode() & 0o777))
    }
    #[cfg(not(unix))]
    file.set_permissions(m.permissions())
}

/// Write `bytes` to a device or FIFO, checking each write and the final flush. (`File` is not
/// buffered, so an error of the device, e.g. ENOSPC on `/dev/full`, is the `write` call's.)
fn stream(path: &Path, bytes: &[u8]) -> Result<(), Reason> {
    let mut file = OpenOptions::new().write(true).open(path).map_err(|e| e.to_string())?;
    file.write_all(bytes).and_then(|()| file.flush()).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names_in(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> =
            fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        v.sort();
        v
    }

    #[test]
    fn a_new_file_and_a_replaced_file_hold_exactly_the_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        assert_eq!(names_in(dir.path()), ["a.txt"], "no temporary file left");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_loop_is_an_error_not_a_hang() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        let e = write_atomic(&a, b"x").unwrap_err();
        let Error::Output { what, reason } = &e else { panic!("{e:?}") };
        assert_eq!(what, &a.display().to_string());
        assert!(reason.contains("symbolic links"), "{e}");
        assert!(e.to_string().starts_with(&format!("cannot write {}: ", a.display())), "{e}");
    }

    #[test]
    fn a_directory_is_refused_and_left_empty() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_atomic(dir.path(), b"x").unwrap_err();
        assert!(
            matches!(&e, Error::Output { reason, .. } if reason == "it is a directory; give the path of a file"),
            "{e}"
        );
        assert!(names_in(dir.path()).is_empty());
    }

    /// The environment variable naming the file [`a_write_under_a_file_size_limit_fails`]
    /// writes, set only in the child process it starts.
    #[cfg(unix)]
    const LIMITED: &str = "DENOC_FILE_TEST_LIMITED_WRITE";

    /// Run by [`a_failed_write_leaves_the_old_file_and_no_temporary_file`] in a child process
    /// whose file-size limit is 0 (a no-op when run by itself).
    #[cfg(unix)]
    #[test]
    fn a_write_under_a_file_size_limit_fails() {
        let Some(path) = std::env::var_os(LIMITED) else { return };
        let e = write_atomic(Path::new(&path), b"new content").unwrap_err();
        assert!(matches!(&e, Error::Output { .. }), "{e}");
        println!("child error: {e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary_file() {
        // a file-size limit of 0 blocks makes every write fail (EFBIG), SIGXFSZ ignored, as
        // root too (a read-only directory would not stop root); the write runs in a child
        // process, this test binary itself
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("arm.toml");
        fs::write(&out, "old").unwrap();
        let exe = std::env::current_exe().unwrap();
        let run = std::process::Command::new("sh")
            .args(["-c", r#"trap '' XFSZ; ulimit -f 0; exec "$0" "$@""#])
            .arg(exe)
            .args(["--exact", "file::tests::a_write_under_a_file_size_limit_fails", "--nocapture", "--test-threads=1"])
            .env(LIMITED, &out)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&run.stdout);
        assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
        assert!(stdout.contains("File too large"), "the write really failed: {stdout}");
        assert_eq!(fs::read_to_string(&out).unwrap(), "old", "the old file is untouched");
        assert_eq!(names_in(dir.path()), ["arm.toml"], "no temporary file left");
    }
}
