//! `validate`, `run` and `bench` refuse a path that is not a regular file (a device behind
//! a symbolic link, a FIFO) with exit 2 and a message, at once, writing nothing.

#![cfg(unix)]

mod common;

use common::*;
use predicates::prelude::*;
use std::time::Duration;

#[test]
fn a_link_to_dev_zero_and_a_fifo_are_refused_by_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let fifo = dir.path().join("pipe.toml");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    for (path, kind) in [(&link, "a character device"), (&fifo, "a FIFO")] {
        for command in [
            vec!["validate"],
            vec!["run", "--out", "out"],
            vec!["bench", "--scene"],
        ] {
            let mut args: Vec<&std::ffi::OsStr> = command.iter().map(|a| a.as_ref()).collect();
            args.push(path.as_os_str());
            throng(dir.path())
                .args(&args)
                .timeout(Duration::from_secs(20))
                .assert()
                .code(2)
                .stderr(predicate::str::contains(format!(
                    "not a regular file ({kind})"
                )));
        }
    }
    assert!(!dir.path().join("out").exists(), "nothing is written");
}
