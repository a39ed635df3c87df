//! What `load` refuses to read: anything but a regular file (a device behind a symbolic
//! link, a FIFO, a directory), and files over the size limit. Each is refused at once,
//! naming the file, without reading or waiting.

use std::path::Path;
use std::time::{Duration, Instant};
use throng_scene::{load, MAX_FILE_BYTES};

fn refused(path: &Path) -> String {
    let started = Instant::now();
    let e = load(path).expect_err("refused");
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "refusing took {:?}",
        started.elapsed()
    );
    let message = e.to_string();
    assert!(message.contains(&path.display().to_string()), "{message}");
    message
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_to_a_device_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let m = refused(&link);
    assert!(m.contains("not a regular file (a character device)"), "{m}");
}

#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_waiting_for_a_writer() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.toml");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let m = refused(&fifo);
    assert!(m.contains("not a regular file (a FIFO)"), "{m}");
}

#[test]
fn a_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("scene.toml");
    std::fs::create_dir(&sub).unwrap();
    let m = refused(&sub);
    assert!(m.contains("not a regular file (a directory)"), "{m}");
}

#[test]
fn a_file_over_the_limit_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    // A sparse file: its length is over the limit, its disk use nothing.
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(MAX_FILE_BYTES + 1).unwrap();
    let m = refused(&big);
    assert!(m.contains("over the 256 MiB a scene file may have"), "{m}");
    // At the limit the file is read (and then refused for what it holds: zero bytes are
    // not a scene).
    file.set_len(1024).unwrap();
    let m = load(&big).unwrap_err().to_string();
    assert!(!m.contains("MiB"), "{m}");
}

#[test]
fn a_byte_order_mark_is_accepted_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = [
        (
            "bom.toml",
            "[[agents]]\nposition = [0, 0]\ngoal = [1, 0]\n".to_owned(),
        ),
        (
            "bom.json",
            r#"{"agents": [{"position": [0, 0], "goal": [1, 0]}]}"#.to_owned(),
        ),
        (
            "bom.xml",
            r#"<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header> <version>1.0</version> <name>bom</name> </header>
  <agent> <name>a</name> <initialConditions> <radius>0.5</radius>
    <position> <x>0</x> <y>0</y> <z>0</z> </position>
    <direction> <x>1</x> <y>0</y> <z>0</z> </direction> <speed>0</speed> </initialConditions>
    <goalSequence> <seekStaticTarget> <targetLocation> <x>5</x> <y>0</y> <z>0</z>
      </targetLocation> <desiredSpeed>1.3</desiredSpeed> </seekStaticTarget> </goalSequence>
  </agent>
</SteerBenchTestCase>"#
                .to_owned(),
        ),
    ];
    for (name, text) in scenes {
        let path = dir.path().join(name);
        std::fs::write(&path, format!("\u{feff}{text}")).unwrap();
        let scene = load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(scene.agents.len(), 1, "{name}");
    }
    // And an error after the mark is still placed on its line and column.
    let path = dir.path().join("bad.json");
    std::fs::write(&path, "\u{feff}{\"agents\": [}").unwrap();
    let m = load(&path).unwrap_err().to_string();
    assert!(m.contains(":1:13"), "{m}");
}
