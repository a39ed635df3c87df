//! Loading large scenes: parsing, validation and placement, without building the world.
//! A SteerSuite test case as big as its `scenarioSpace` (a 200 m × 200 m world, 5 000
//! random boxes, 5 000 random agents with three random targets each), and the same in
//! Throng's TOML (a 5 000-obstacle file and a random group of 5 000 agents), and a lattice
//! of 40 000 touching agents, one polygon of 100 000 vertices, a SteerSuite case listing
//! 10 000 agents one by one, 20 000 small boxes, and a SteerSuite region of a million boxes.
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

/// A TOML scene of `obstacles` half-metre boxes on a lattice over 200 m by 200 m and
/// `agents` placed at random among them, all heading past the lattice's corner.
fn toml_scene(obstacles: u32, agents: u32) -> String {
    let mut text = format!(
        "[simulation]\nseed = 1\n[defaults]\nradius = 0.5\n[[groups]]\nkind = \"random\"\n\
         min = [-100.0, -100.0]\nmax = [100.0, 100.0]\ncount = {agents}\n\
         goal = [100.5, 100.5]\n"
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

/// A SteerSuite case listing `n` agents one by one (each its own `<agent>` element).
fn steersuite_agents(n: u32) -> String {
    let mut text = String::from(
        r#"<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header> <version>1.0</version> <name>agents</name>
    <worldBounds> <xmin>-1000</xmin> <xmax>1000</xmax> <ymin>0</ymin> <ymax>0</ymax>
      <zmin>-1000</zmin> <zmax>1000</zmax> </worldBounds> </header>
"#,
    );
    for k in 0..n {
        let (x, z) = (-900 + (k % 100) as i32 * 18, -900 + (k / 100) as i32 * 18);
        text += &format!(
            "  <agent> <name>a{k}</name> <initialConditions> <radius>0.5</radius>\
             <position> <x>{x}</x> <y>0</y> <z>{z}</z> </position>\
             <direction> <x>1</x> <y>0</y> <z>0</z> </direction> <speed>0</speed>\
             </initialConditions> <goalSequence> <seekStaticTarget> <targetLocation>\
             <x>{}</x> <y>0</y> <z>{z}</z> </targetLocation> <desiredSpeed>1.3</desiredSpeed>\
             <timeDuration>1000</timeDuration> </seekStaticTarget> </goalSequence> </agent>\n",
            x + 5
        );
    }
    text + "</SteerBenchTestCase>\n"
}

/// A SteerSuite case with one `obstacleRegion` of `boxes` boxes of side 0.5 m over a 2 km
/// square, and one agent.
fn steersuite_region(boxes: u32) -> String {
    format!(
        r#"<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header> <version>1.0</version> <name>region</name>
    <worldBounds> <xmin>-1000</xmin> <xmax>1000</xmax> <ymin>0</ymin> <ymax>0</ymax>
      <zmin>-1000</zmin> <zmax>1000</zmax> </worldBounds> </header>
  <obstacleRegion> <numObstacles>{boxes}</numObstacles>
    <regionBounds> <xmin>-1000</xmin> <xmax>1000</xmax> <ymin>0</ymin> <ymax>0</ymax>
      <zmin>-1000</zmin> <zmax>1000</zmax> </regionBounds> <obstacleSize>0.5</obstacleSize>
  </obstacleRegion>
  <agent> <name>a</name> <initialConditions> <radius>0.5</radius>
    <position> <x>0</x> <y>0</y> <z>0</z> </position>
    <direction> <x>1</x> <y>0</y> <z>0</z> </direction> <speed>0</speed> </initialConditions>
    <goalSequence> <seekStaticTarget> <targetLocation> <x>5</x> <y>0</y> <z>0</z>
      </targetLocation> <desiredSpeed>1.3</desiredSpeed> </seekStaticTarget> </goalSequence>
  </agent>
</SteerBenchTestCase>
"#
    )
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
    let agents = steersuite_agents(10_000);
    group.throughput(Throughput::Elements(10_000));
    group.bench_function("steersuite_10000_agents", |b| {
        b.iter(|| {
            parse_str(
                black_box(&agents),
                Format::SteerSuiteXml,
                Path::new("agents.xml"),
            )
            .expect("it loads")
        })
    });
    let boxes = toml_scene(20_000, 1);
    group.throughput(Throughput::Elements(20_000));
    group.bench_function("toml_20000_obstacles", |b| {
        b.iter(|| {
            parse_str(black_box(&boxes), Format::Toml, Path::new("boxes.toml")).expect("it loads")
        })
    });
    group.finish();

    // A million boxes take seconds an iteration: a few samples, reported on their own.
    let mut slow = c.benchmark_group("load_slow");
    slow.sample_size(10)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(1));
    let region = steersuite_region(1_000_000);
    slow.throughput(Throughput::Elements(1_000_000));
    slow.bench_function("steersuite_region_1000000_boxes", |b| {
        b.iter(|| {
            parse_str(
                black_box(&region),
                Format::SteerSuiteXml,
                Path::new("region.xml"),
            )
            .expect("it loads")
        })
    });
    slow.finish();
}

criterion_group!(benches, bench_load);
criterion_main!(benches);
