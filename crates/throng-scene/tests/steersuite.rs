//! Every SteerSuite sample test case loads and builds a world.

use std::path::Path;

const SAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/steersuite");

#[test]
fn every_sample_loads_and_builds() {
    let dir = Path::new(SAMPLES);
    let Ok(entries) = std::fs::read_dir(dir) else {
        println!("skipped: no SteerSuite samples at {}", dir.display());
        return;
    };
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for f in &files {
        let scene = throng_scene::load(f).unwrap_or_else(|e| panic!("{e}"));
        let (world, handles, _) = scene.build_world().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(world.len(), scene.agents.len());
        assert_eq!(handles.len(), scene.agents.len());
        println!("{}", scene.describe());
    }
}
