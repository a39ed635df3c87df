//! `[simulation] nav_memory_mib` and `roadmap_replan`: read, range-checked as written, and
//! handed to the navigator the scene builds.

use std::path::Path;
use throng_scene::{parse_str, Format};

fn scene(simulation: &str) -> Result<throng_scene::Scene, throng_scene::SceneError> {
    let text =
        format!("[simulation]\n{simulation}\n[[agents]]\nposition = [0, 0]\ngoal = [1, 0]\n");
    parse_str(&text, Format::Toml, Path::new("budget.toml"))
}

#[test]
fn the_navigation_budget_reaches_the_navigator() {
    let default = scene("").unwrap();
    assert_eq!(default.simulation.nav_memory_mib, 1024);
    let (_, _, nav) = default.build_world().unwrap();
    assert_eq!(nav.config().memory_budget, 1 << 30);
    let small = scene("nav_memory_mib = 64").unwrap();
    let (_, _, nav) = small.build_world().unwrap();
    assert_eq!(nav.config().memory_budget, 64 << 20);
}

#[test]
fn a_budget_out_of_range_is_refused_where_it_is_written() {
    for bad in ["0", "1048577"] {
        let e = scene(&format!("nav_memory_mib = {bad}")).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("budget.toml:2:"), "{m}");
        assert!(m.contains("simulation.nav_memory_mib"), "{m}");
        assert!(m.contains(&format!("got {bad}")), "{m}");
    }
}

#[test]
fn the_roadmap_replan_interval_reaches_the_navigator_and_is_range_checked() {
    let default = scene("").unwrap();
    let (_, _, nav) = default.build_world().unwrap();
    assert_eq!(nav.config().roadmap.replan_interval, 1.0);
    let every_step = scene("roadmap_replan = 0").unwrap();
    let (_, _, nav) = every_step.build_world().unwrap();
    assert_eq!(nav.config().roadmap.replan_interval, 0.0);
    for bad in ["-1", "1e5"] {
        let e = scene(&format!("roadmap_replan = {bad}")).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("budget.toml:2:"), "{m}");
        assert!(m.contains("simulation.roadmap_replan"), "{m}");
        assert!(m.contains(bad), "{m}");
    }
}
