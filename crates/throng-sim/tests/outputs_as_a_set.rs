//! A run's files published as one set: nothing of a run is visible before it stops, a run
//! that fails or is cancelled leaves the folder as it was and nothing beside it, a second run
//! replaces the first run's set whole, two runs never share a folder, and the size of a run's
//! files is known beforehand.

mod common;

use common::*;
use std::collections::BTreeMap;
use std::fs;
use std::io;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use throng_sim::output::estimate::SizeEstimate;
use throng_sim::{
    FrameAgent, FrameSink, OutputError, OutputOptions, RunError, RunOptions, Simulation,
};

const ALL: OutputOptions = OutputOptions {
    sqlite: true,
    svg: true,
    html: true,
};

/// Every entry of `dir` with its bytes (`None` for a folder), by name.
fn snapshot(dir: &Path) -> BTreeMap<String, Option<Vec<u8>>> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let bytes = e
                .file_type()
                .unwrap()
                .is_file()
                .then(|| fs::read(e.path()).unwrap());
            (e.file_name().to_string_lossy().into_owned(), bytes)
        })
        .collect()
}

fn names(dir: &Path) -> Vec<String> {
    snapshot(dir).into_keys().collect()
}

/// A run of `scenes/head_on.toml` limited to `steps`.
fn head_on(steps: u64) -> Simulation {
    let options = RunOptions {
        steps: Some(steps),
        ..RunOptions::default()
    };
    Simulation::with_options(&shipped("head_on.toml"), options).unwrap()
}

/// A sink that fails at state `at`.
struct FailAt(u64);

impl FrameSink for FailAt {
    fn frame(&mut self, step: u64, _agents: &[FrameAgent]) -> io::Result<()> {
        if step == self.0 {
            Err(io::Error::other("disk full"))
        } else {
            Ok(())
        }
    }
}

#[test]
fn nothing_of_a_run_is_in_its_folder_before_it_stops() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let mut sim = head_on(20);
    sim.record_to(&out, ALL).unwrap();
    for _ in 0..5 {
        sim.step().unwrap();
    }
    assert!(!out.exists(), "the folder appears only when the run stops");
    sim.run().unwrap();
    assert_eq!(
        names(&out),
        [
            "summary.json",
            "trajectories.csv",
            "trajectories.sqlite",
            "trajectories.svg",
            "view.json",
            "viewer.html"
        ]
    );
    assert_eq!(
        names(tmp.path()),
        ["run"],
        "no staging folder or lock is left"
    );
    let written: Vec<_> = sim.written().iter().map(|p| p.parent().unwrap()).collect();
    assert!(written.iter().all(|p| *p == out), "{:?}", sim.written());
}

#[test]
fn a_second_run_replaces_the_first_runs_files_as_a_whole() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let mut first = head_on(10);
    first.record_to(&out, ALL).unwrap();
    first.run().unwrap();
    let mut second = head_on(4);
    second.record_to(&out, OutputOptions::default()).unwrap();
    second.run().unwrap();
    assert_eq!(names(&out), ["summary.json", "trajectories.csv"]);
    let csv = fs::read_to_string(out.join("trajectories.csv")).unwrap();
    assert!(
        csv.lines().last().unwrap().starts_with("4,"),
        "the second run's CSV"
    );
    assert_eq!(names(tmp.path()), ["run"]);
}

#[test]
fn a_cancelled_run_leaves_the_previous_set_intact_and_nothing_beside_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let mut first = head_on(10);
    first.record_to(&out, OutputOptions::default()).unwrap();
    first.run().unwrap();
    let before = snapshot(&out);

    let stop = Arc::new(AtomicBool::new(false));
    let mut sim = head_on(50);
    let flag = Arc::clone(&stop);
    sim.cancel_when(move || flag.load(Ordering::Relaxed));
    sim.record_to(&out, ALL).unwrap();
    for _ in 0..3 {
        assert_eq!(sim.step().unwrap(), None);
    }
    stop.store(true, Ordering::Relaxed);
    match sim.step() {
        Err(RunError::Cancelled { step }) => assert_eq!(step, 3),
        other => panic!("expected a cancelled run, got {other:?}"),
    }
    assert_eq!(sim.world().steps(), 3, "it stopped between two steps");
    assert!(matches!(sim.step(), Err(RunError::Halted)));
    assert!(sim.summary().is_none());
    assert_eq!(snapshot(&out), before, "the previous outputs are intact");
    assert_eq!(
        names(tmp.path()),
        ["run"],
        "no staging folder or lock is left"
    );
}

#[test]
fn a_cancellation_during_the_last_step_publishes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let mut sim = head_on(2);
    // Asked before each of the two steps, then once more before the files are published:
    // the third answer is yes.
    let asked = Arc::new(std::sync::atomic::AtomicU32::new(0));
    let count = Arc::clone(&asked);
    sim.cancel_when(move || count.fetch_add(1, Ordering::Relaxed) >= 2);
    sim.record_to(&out, OutputOptions::default()).unwrap();
    assert_eq!(sim.step().unwrap(), None);
    assert!(matches!(sim.step(), Err(RunError::Cancelled { step: 2 })));
    assert_eq!(asked.load(Ordering::Relaxed), 3);
    assert!(sim.summary().is_none());
    assert!(!out.exists());
    assert_eq!(names(tmp.path()), Vec::<String>::new());
}

#[test]
fn a_failed_run_removes_the_folders_it_created_and_only_those() {
    let tmp = tempfile::tempdir().unwrap();
    fs::create_dir(tmp.path().join("a")).unwrap();
    let out = tmp.path().join("a/b/c/d");
    let mut sim = head_on(20);
    sim.record_to(&out, ALL).unwrap();
    assert!(
        tmp.path().join("a/b/c").is_dir(),
        "the parents exist while it runs"
    );
    sim.add_sink(Box::new(FailAt(4)));
    let e = sim.run().unwrap_err();
    assert!(matches!(e, RunError::Io(_)), "{e}");
    assert_eq!(names(tmp.path()), ["a"], "a was there before");
    assert_eq!(names(&tmp.path().join("a")), Vec::<String>::new());
}

#[test]
fn a_second_run_into_a_folder_in_use_is_refused_until_the_first_ends() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let mut first = head_on(10);
    first.record_to(&out, OutputOptions::default()).unwrap();
    let mut second = head_on(10);
    match second.record_to(&out, OutputOptions::default()) {
        Err(OutputError::Busy { lock, .. }) => {
            assert_eq!(lock.file_name().unwrap(), ".run.throng.lock")
        }
        other => panic!("expected a busy folder, got {other:?}"),
    }
    first.run().unwrap();
    second.record_to(&out, OutputOptions::default()).unwrap();
    second.run().unwrap();
    assert_eq!(names(tmp.path()), ["run"]);
}

#[test]
fn a_folder_with_files_a_run_did_not_write_is_refused_and_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("notes.txt"), "mine").unwrap();
    fs::write(out.join("trajectories.csv"), "old").unwrap();
    let mut sim = head_on(5);
    let e = sim.record_to(&out, OutputOptions::default()).unwrap_err();
    assert!(matches!(e, OutputError::Refused { .. }), "{e}");
    assert!(e.to_string().contains("notes.txt"), "{e}");
    assert_eq!(names(&out), ["notes.txt", "trajectories.csv"]);
    assert_eq!(names(tmp.path()), ["run"]);
}

#[test]
fn leftovers_of_killed_runs_are_removed_by_the_next_run_into_the_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    for left in [
        ".run.throng-0123456789abcdef.staging",
        ".run.throng-fedcba9876543210.old",
    ] {
        fs::create_dir(tmp.path().join(left)).unwrap();
        fs::write(tmp.path().join(left).join("trajectories.csv"), "x").unwrap();
    }
    // Not a name Throng makes, or another folder's: kept.
    fs::create_dir(tmp.path().join(".run.throng-mine.staging")).unwrap();
    fs::create_dir(tmp.path().join(".other.throng-0123456789abcdef.staging")).unwrap();
    // A temporary file of an earlier version, inside the folder.
    fs::create_dir(&out).unwrap();
    fs::write(out.join(".trajectories.csv.4242.tmp"), "x").unwrap();
    let mut sim = head_on(5);
    sim.record_to(&out, OutputOptions::default()).unwrap();
    sim.run().unwrap();
    assert_eq!(
        names(tmp.path()),
        [
            ".other.throng-0123456789abcdef.staging",
            ".run.throng-mine.staging",
            "run"
        ]
    );
    assert_eq!(names(&out), ["summary.json", "trajectories.csv"]);
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_planted_in_the_folder_redirects_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let victim = tmp.path().join("victim.txt");
    fs::write(&victim, "precious").unwrap();
    let out = tmp.path().join("run");
    fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&victim, out.join("trajectories.csv")).unwrap();
    std::os::unix::fs::symlink(&victim, out.join("summary.json")).unwrap();
    let mut sim = head_on(5);
    sim.record_to(&out, OutputOptions::default()).unwrap();
    sim.run().unwrap();
    assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
    for f in ["trajectories.csv", "summary.json"] {
        let meta = fs::symlink_metadata(out.join(f)).unwrap();
        assert!(meta.file_type().is_file(), "{f} is a file of its own");
    }
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_as_the_folder_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let real = tmp.path().join("real");
    fs::create_dir(&real).unwrap();
    let out = tmp.path().join("run");
    std::os::unix::fs::symlink(&real, &out).unwrap();
    let e = head_on(5)
        .record_to(&out, OutputOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("symbolic link"), "{e}");
}

#[test]
fn the_size_estimate_is_near_what_a_run_writes() {
    // Circle's 250 agents are all there in every one of the first 300 states.
    let scene = shipped("circle.toml");
    let options = RunOptions {
        steps: Some(300),
        record_every: 3,
        ..RunOptions::default()
    };
    let mut sim = Simulation::with_options(&scene, options).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let outputs = OutputOptions {
        sqlite: true,
        svg: true,
        html: false,
    };
    sim.record_to(&out, outputs).unwrap();
    let summary = sim.run().unwrap();
    assert_eq!(summary.steps, 300);
    let e = SizeEstimate::new(&scene, sim.step_limit(), 3);
    assert_eq!((e.agents, e.states), (250, 101));
    let size = |f: &str| fs::metadata(out.join(f)).unwrap().len() as f64;
    for (file, estimate) in [
        ("trajectories.csv", e.csv),
        ("trajectories.sqlite", e.sqlite),
    ] {
        let ratio = estimate as f64 / size(file);
        assert!((0.8..1.25).contains(&ratio), "{file}: {ratio}");
    }
    assert!(size("trajectories.svg") <= e.svg as f64, "an upper bound");
    let total = e.total(outputs) as f64;
    let written: f64 = sim
        .written()
        .iter()
        .map(|p| fs::metadata(p).unwrap().len() as f64)
        .sum();
    assert!(
        (0.8..1.5).contains(&(total / written)),
        "{total} vs {written}"
    );
}

#[test]
fn the_size_estimate_counts_spawned_agents_and_saturates() {
    let scene = shared("spawn_exit.toml");
    let e = SizeEstimate::new(&scene, 3000, 1);
    assert_eq!(e.agents, 31, "one scene agent and 30 from the spawner");
    assert_eq!(e.states, 3001);
    let huge = SizeEstimate::new(&scene, u64::MAX, 1);
    assert_eq!(huge.csv, u64::MAX);
    assert_eq!(huge.total(ALL), u64::MAX);
}
