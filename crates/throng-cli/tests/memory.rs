//! A scene in which every one of 1 000 agents has its own flow-field goal would need 21 GB
//! of fields; navigation keeps to its memory budget, so the run fits in a 3 GB address
//! space, and says how many agents follow the roadmap instead.

mod common;

use common::*;

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn a_thousand_flow_field_goals_run_within_a_three_gigabyte_address_space() {
    if std::process::Command::new("prlimit")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("prlimit is not installed: the address-space limit cannot be set; skipped");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let bin = assert_cmd::cargo::cargo_bin("throng");
    let status = std::process::Command::new("prlimit")
        .arg("--as=3000000000")
        .arg(&bin)
        .arg("run")
        .arg(shared_scene("many_goals.toml"))
        .args(["--steps", "3", "--quiet", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success(), "{status}");
    let s = summary(&out);
    assert_eq!(s["steps"], 3);
    let peak = s["nav_cache_peak_bytes"]
        .as_u64()
        .expect("the peak is reported");
    // Within the default budget of 1 GiB, and the roadmap that the rest follow.
    assert!(peak <= (1 << 30) + (64 << 20), "{peak}");
    assert!(peak > 512 << 20, "the budget was used: {peak}");
    let switched = s["nav_over_budget"].as_u64().unwrap();
    assert!((900..1000).contains(&switched), "{switched}");
}
