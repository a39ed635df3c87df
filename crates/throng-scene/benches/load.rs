//! Loading large scenes: parsing, validation and placement, without building the world.
//! A SteerSuite test case as big as its `scenarioSpace` (a 200 m × 200 m world, 5 000
//! random boxes, 5 000 random agents with three random targets each), and the same in
//! Throng's TOML (a 5 000-obstacle file and a random group of 5 000 agents), and a lattice
//! of 40 000 touching agents, and one polygon of 100 000 vertices.
//!
//! `cargo bench -p throng-scene --bench load`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;
use throng_scene::{parse_str, Format};

fn steersuite_case(boxes: u32, agents: u32) -> String {
    let seek = "<seekStaticTarget><targetLocation><random>true</random></targetLocation>\
                <desiredSpeed>1.3</desiredSpeed></seekStaticTarget>";
    format!(
        r#"<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header>
    <version>1.0</version>
    <name>big</name>
    <worldBounds> <xmin>-100</xmin> <xmax>100</xmax> <ymin>0</ymin> <ymax>0</ymax>
      <zmin>-100</zmin> <zmax>100</zmax> </worldBounds>
  </header>
  <obstacle> <xmin>-100</xmin> <xmax>-99</xmax> <ymin>0</ymin> <ymax>1</ymax> <zmin>-100</zmin> <zmax>100</zmax> </obstacle>
  <obstacle> <xmin>99</xmin> <xmax>100</xmax> <ymin>0</ymin> <ymax>1</ymax> <zmin>-100</zmin> <zmax>100</zmax> </obstacle>
  <obstacleRegion>
    <numObstacles>{boxes}</numObstacles>
    <regionBounds> <xmin>-100</xmin> <xmax>100</xmax> <ymin>0</ymin> <ymax>0</ymax>
      <zmin>-100</zmin> <zmax>100</zmax> </regionBounds>
    <obstacleSize>0.98</obstacleSize>
  </obstacleRegion>
  <agentRegion>
    <numAgents>{agents}</numAgents>
    <regionBounds> <xmin>-100</xmin> <xmax>100</xmax> <ymin>0</ymin> <ymax>0</ymax>
      <zmin>-100</zmin> <zmax>100</zmax> </regionBounds>
    <initialConditions> <radius>0.5</radius> </initialConditions>
    <goalSequence>{seek}{seek}{seek}</goalSequence>
  </agentRegion>
</SteerBenchTestCase>"#
    )
}

fn toml_scene(obstacles: u32, agents: u32) -> String {
    let mut text = format!(
        "[simulation]\nseed = 1\n[defaults]\nradius = 0.5\n[[groups]]\nkind = \"random\"\n\
         min = [-100.0, -100.0]\nmax = [100.0, 100.0]\ncount = {agents}\n\
         goal = [0.0, 0.0]\n"
    );
    let side = (obstacles as f32).sqrt().ceil() as u32;
    for k in 0..obstacles {
        let (x, y) = (
            -99.0 + 198.0 * (k % side) as f32 / side as f32,
            -99.0 + 198.0 * (k / side) as f32 / side as f32,
        );
        text += &format!(
            "[[obstacles]]\nvertices = [[{x}, {y}], [{}, {y}], [{}, {}], [{x}, {}]]\n",
            x + 0.5,
            x + 0.5,
            y + 0.5,
            y + 0.5
        );
    }
    text
}

fn bench_load(c: &mut Criterion) {
    let mut group = c.benchmark_group("load");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    let xml = steersuite_case(5000, 5000);
    group.throughput(Throughput::Elements(10_000));
    group.bench_function("steersuite_5000_boxes_5000_agents", |b| {
        b.iter(|| {
            parse_str(black_box(&xml), Format::SteerSuiteXml, Path::new("big.xml"))
                .expect("the case loads")
        })
    });
    let toml = toml_scene(5000, 5000);
    group.bench_function("toml_5000_obstacles_5000_agents", |b| {
        b.iter(|| {
            parse_str(black_box(&toml), Format::Toml, Path::new("big.toml")).expect("it loads")
        })
    });
    // 40 000 agents on a lattice, each touching its neighbours (spacing = diameter): the
    // overlap check sees every pair at exactly the contact distance.
    let grid = "[[groups]]\nkind = \"grid\"\norigin = [0, 0]\ncolumns = 200\nrows = 200\n\
                spacing = 1.0\nagent_radius = 0.5\ngoal_offset = [0, 500]\n";
    group.throughput(Throughput::Elements(40_000));
    group.bench_function("grid_40000", |b| {
        b.iter(|| {
            parse_str(black_box(grid), Format::Toml, Path::new("grid.toml")).expect("it loads")
        })
    });
    // One polygon of 100 000 vertices (a boundary circle of radius 1 km round one agent):
    // the repeated-vertex and self-crossing checks.
    let mut polygon = String::from("[[agents]]\nposition = [0, 0]\ngoal = [10, 0]\n[[obstacles]]\nkind = \"boundary\"\nvertices = [");
    for k in 0..100_000 {
        // Clockwise, as a boundary runs.
        let a = -std::f64::consts::TAU * k as f64 / 100_000.0;
        polygon += &format!("[{:.4}, {:.4}],", 1000.0 * a.cos(), 1000.0 * a.sin());
    }
    polygon += "]\n";
    group.throughput(Throughput::Elements(100_000));
    group.bench_function("polygon_100000_vertices", |b| {
        b.iter(|| {
            parse_str(black_box(&polygon), Format::Toml, Path::new("ring.toml")).expect("it loads")
        })
    });
    group.finish();
}

criterion_group!(benches, bench_load);
criterion_main!(benches);
