//! Output files: the one function behind every `--out`.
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

use anyhow::{bail, Context};
use std::fs::{self, File, Metadata, OpenOptions};
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

/// More links than this in a row is a loop (Linux's own limit is 40).
const MAX_SYMLINKS: usize = 40;

/// Write `bytes` to `path` as the module doc says: atomically over a regular file or a new
/// path, as a stream to a character device or a FIFO, through symbolic links.
///
/// # Errors
/// A path naming a directory, a block device or a socket; a missing directory; a symbolic-link
/// loop; any I/O error (the message names the path and the operating system's reason, e.g.
/// "No space left on device"). Nothing is left behind on failure.
pub fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let shown = path.display();
    // `metadata` follows every link, the kernel's own (`/dev/stdout` → `/proc/self/fd/1` →
    // a pipe) included
    match fs::metadata(path) {
        Ok(m) => match Kind::of(&m) {
            Kind::Regular => {
                let is_link = fs::symlink_metadata(path).is_ok_and(|l| l.file_type().is_symlink());
                let target = if is_link {
                    fs::canonicalize(path).with_context(|| format!("cannot write {shown}"))?
                } else {
                    path.to_path_buf()
                };
                replace(path, &target, Some(&m), bytes)
            }
            Kind::Stream => stream(path, bytes),
            Kind::Refused(what) => bail!("cannot write {shown}: it is {what}; give the path of a file"),
        },
        Err(e) if e.kind() == ErrorKind::NotFound => {
            // a new file, or a link (chain) to one still to be made
            let target = dangling_target(path).with_context(|| format!("cannot write {shown}"))?;
            replace(path, &target, None, bytes)
        }
        Err(e) => Err(e).with_context(|| format!("cannot write {shown}")),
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
fn dangling_target(path: &Path) -> anyhow::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_SYMLINKS {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e.into()),
        }
    }
    bail!("more than {MAX_SYMLINKS} symbolic links in a row (a loop?)")
}

/// Write a temporary file next to `target`, give it the permissions of the file it replaces
/// (or those of a new file), flush it to disk and rename it over `target`.
fn replace(path: &Path, target: &Path, existing: Option<&Metadata>, bytes: &[u8]) -> anyhow::Result<()> {
    let shown = path.display();
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        bail!("cannot write {shown}: directory '{}' does not exist", dir.display());
    }
    let mut builder = tempfile::Builder::new();
    builder.prefix(".denoc-").suffix(".tmp");
    // a new file gets the usual permissions (0666 less the umask), not the owner-only 0600 of
    // a temporary file
    #[cfg(unix)]
    if existing.is_none() {
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    }
    let mut tmp = builder
        .tempfile_in(dir)
        .with_context(|| format!("cannot write {shown}: cannot create a file in '{}'", dir.display()))?;
    tmp.write_all(bytes).with_context(|| format!("cannot write {shown}"))?;
    if let Some(m) = existing {
        keep_owner_and_mode(tmp.as_file(), m)
            .with_context(|| format!("cannot write {shown}: cannot keep its permissions"))?;
    }
    tmp.as_file().sync_all().with_context(|| format!("cannot write {shown}"))?;
    // on error the temporary file is removed when `tmp` is dropped
    tmp.persist(target).map_err(|e| e.error).with_context(|| format!("cannot write {shown}"))?;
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
fn stream(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let shown = path.display();
    let mut file = OpenOptions::new().write(true).open(path).with_context(|| format!("cannot write {shown}"))?;
    file.write_all(bytes).and_then(|()| file.flush()).with_context(|| format!("cannot write {shown}"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_file_and_a_replaced_file_hold_exactly_the_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        write(&path, b"first").unwrap();
        write(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_loop_is_an_error_not_a_hang() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        let e = write(&a, b"x").unwrap_err();
        assert!(format!("{e:#}").contains("symbolic links"), "{e:#}");
    }
}
