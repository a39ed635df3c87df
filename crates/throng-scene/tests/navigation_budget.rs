//! `[simulation] nav_memory_mib`: read, range-checked as written, and handed to the
//! navigator the scene builds.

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
