//! `--out FILE` of every command (issue 14): a regular file is replaced atomically and keeps
//! its permissions, a symbolic link is followed, a device node or a FIFO receives a stream
//! (every write checked) and is never replaced, a directory is refused, and a failed write
//! leaves nothing behind.
//!
//! The system's own nodes are only ever reached through links made in a temporary directory:
//! a regression would then replace the link, not `/dev/null` of the machine running the tests.

#![cfg(unix)]

mod common;

use common::{arg, denoc};
use std::fs;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::Path;
use std::process::Command;

/// What `convert planar-2r --to toml` prints: the bytes every `--out` below must receive.
fn planar_toml() -> String {
    denoc(["convert", "planar-2r", "--to", "toml"]).expect_code(0).stdout
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    v.sort();
    v
}

fn is_char_device(p: &Path) -> bool {
    fs::metadata(p).unwrap().file_type().is_char_device()
}

#[test]
fn a_full_device_reports_no_space_through_a_symlink() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("arm.toml");
    std::os::unix::fs::symlink("/dev/full", &link).unwrap();
    let run = denoc(["convert", "planar-2r", "--to", "toml", "--out", arg(&link)]).expect_code(2);
    assert!(run.stderr.contains("No space left on device"), "{}", run.stderr);
    assert!(run.stderr.contains(arg(&link)), "the path is named: {}", run.stderr);
    assert!(!run.stdout.contains("wrote"), "{}", run.stdout);
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link is still a link");
    assert!(is_char_device(Path::new("/dev/full")), "/dev/full is still a device");
    assert_eq!(names_in(dir.path()), ["arm.toml"], "no temporary file left");
}

#[test]
fn a_device_node_is_written_to_and_never_replaced() {
    let dir = tempfile::tempdir().unwrap();
    // a null device of our own (mknod needs root, as in containers and CI); else /dev/null
    let node = dir.path().join("null");
    let made = Command::new("mknod").args([arg(&node), "c", "1", "3"]).status().is_ok_and(|s| s.success());
    let link = dir.path().join("to-null.urdf");
    std::os::unix::fs::symlink("/dev/null", &link).unwrap();
    let mut outs = vec![link.clone()];
    if made {
        outs.push(node.clone());
    }
    for out in &outs {
        let run = denoc(["convert", "planar-2r", "--to", "urdf", "--out", arg(out)]).expect_code(0);
        assert!(run.stdout.starts_with("wrote "), "{}", run.stdout);
        assert!(is_char_device(out), "{}: still a character device", out.display());
    }
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    let mut want = vec!["to-null.urdf".to_string()];
    if made {
        want.insert(0, "null".into());
    }
    assert_eq!(names_in(dir.path()), want, "no temporary file left");
}

#[test]
fn dev_stdout_is_a_stream_through_the_kernel_links() {
    // link → /dev/stdout → /proc/self/fd/1 → the test's pipe: nothing to rename over
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("out.toml");
    std::os::unix::fs::symlink("/dev/stdout", &link).unwrap();
    let run = denoc(["convert", "planar-2r", "--to", "toml", "--out", arg(&link)]).expect_code(0);
    assert_eq!(run.stdout, format!("{}wrote {} (toml, 2 joints)\n", planar_toml(), arg(&link)));
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
}

#[test]
fn a_fifo_receives_the_bytes_and_stays_a_fifo() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.toml");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    // opened for reading and writing, a FIFO never blocks (Linux): denoc's write goes into
    // its buffer, and a denoc that renamed over the FIFO instead fails the test, not hangs it
    let mut end = fs::OpenOptions::new().read(true).write(true).open(&fifo).unwrap();
    denoc(["convert", "planar-2r", "--to", "toml", "--out", arg(&fifo)]).expect_code(0);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut buf = vec![0u8; 1 << 16];
        let n = std::io::Read::read(&mut end, &mut buf).unwrap();
        tx.send(String::from_utf8_lossy(&buf[..n]).into_owned()).unwrap();
    });
    let got = rx.recv_timeout(std::time::Duration::from_secs(10)).expect("denoc wrote into the FIFO");
    assert_eq!(got, planar_toml());
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(names_in(dir.path()), ["pipe.toml"]);
}

#[test]
fn replacing_a_file_keeps_its_mode_directly_and_through_a_symlink() {
    let dir = tempfile::tempdir().unwrap();
    let secret = dir.path().join("secret.toml");
    fs::write(&secret, "old").unwrap();
    fs::set_permissions(&secret, fs::Permissions::from_mode(0o600)).unwrap();
    fs::create_dir(dir.path().join("real")).unwrap();
    let target = dir.path().join("real").join("arm.toml");
    fs::write(&target, "old").unwrap();
    fs::set_permissions(&target, fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.path().join("link.toml");
    std::os::unix::fs::symlink("real/arm.toml", &link).unwrap();

    for (out, file, mode) in [(&secret, &secret, 0o600), (&link, &target, 0o640)] {
        denoc(["convert", "planar-2r", "--to", "toml", "--out", arg(out)]).expect_code(0);
        assert_eq!(fs::read_to_string(file).unwrap(), planar_toml());
        let got = fs::metadata(file).unwrap().permissions().mode() & 0o777;
        assert_eq!(got, mode, "{}: mode {got:o}", out.display());
    }
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link is still a link");
    assert_eq!(names_in(dir.path()), ["link.toml", "real", "secret.toml"]);
    assert_eq!(names_in(&dir.path().join("real")), ["arm.toml"], "the temporary file was made next to the target");
}

#[test]
fn a_dangling_symlink_makes_its_target() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("link.toml");
    std::os::unix::fs::symlink("made.toml", &link).unwrap();
    denoc(["convert", "planar-2r", "--to", "toml", "--out", arg(&link)]).expect_code(0);
    assert_eq!(fs::read_to_string(dir.path().join("made.toml")).unwrap(), planar_toml());
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
}

#[test]
fn a_directory_is_refused_with_a_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("out.toml");
    fs::create_dir(&sub).unwrap();
    let run = denoc(["convert", "planar-2r", "--to", "toml", "--out", arg(&sub)]).expect_code(2);
    assert!(run.stderr.contains("is a directory") && run.stderr.contains(arg(&sub)), "{}", run.stderr);
    assert!(sub.is_dir() && names_in(&sub).is_empty());
}

#[test]
fn a_failed_write_leaves_the_old_file_and_no_temporary_file() {
    // a file-size limit of 0 blocks makes every write fail (EFBIG), SIGXFSZ ignored
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("arm.toml");
    fs::write(&out, "old").unwrap();
    let script = format!(
        "trap '' XFSZ; ulimit -f 0; exec '{}' convert planar-2r --to toml --out '{}'",
        assert_cmd::cargo::cargo_bin("denoc").display(),
        arg(&out)
    );
    let run = Command::new("sh").args(["-c", &script]).output().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("cannot write") && stderr.contains("File too large"), "{stderr}");
    assert_eq!(fs::read_to_string(&out).unwrap(), "old", "the old file is untouched");
    assert_eq!(names_in(dir.path()), ["arm.toml"], "no temporary file left");
}

#[test]
fn simulate_and_report_write_through_the_same_function() {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("run.csv");
    std::os::unix::fs::symlink("/dev/full", &full).unwrap();
    let sim = ["simulate", "planar-2r", "--controller", "pd", "--trajectory", "demo", "--duration", "0.2", "--out"];
    let run = denoc(sim.iter().copied().chain([arg(&full)])).expect_code(2);
    assert!(run.stderr.contains("No space left on device"), "{}", run.stderr);
    let csv = dir.path().join("kept.csv");
    fs::write(&csv, "old").unwrap();
    fs::set_permissions(&csv, fs::Permissions::from_mode(0o600)).unwrap();
    denoc(sim.iter().copied().chain([arg(&csv)])).expect_code(0);
    assert!(fs::read_to_string(&csv).unwrap().lines().count() > 2);
    assert_eq!(fs::metadata(&csv).unwrap().permissions().mode() & 0o777, 0o600);
    assert_eq!(names_in(dir.path()), ["kept.csv", "run.csv"]);
}
