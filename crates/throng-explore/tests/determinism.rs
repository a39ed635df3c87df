//! A run is a function of its world and settings: bitwise the same records, map and paths
//! on 1, 2 or 16 threads and on every run; a different seed changes what the seeded
//! streams (lidar noise, information-gain samples) draw, and nothing else is random.

use throng_explore::{builtin, Exploration, ExploreConfig, StepOutcome, StrategyConfig};

/// Every number a run produced, as bits: records, path lengths, map, trails.
fn fingerprint(run: &Exploration) -> Vec<u64> {
    let mut out = Vec::new();
    let records = run.records();
    for (k, r) in records.rows().iter().enumerate() {
        out.extend([
            r.step,
            r.time.to_bits(),
            r.known_fraction.to_bits(),
            r.entropy_bits.to_bits(),
            r.frontiers as u64,
            r.reachable_frontiers as u64,
            r.blacklisted as u64,
            r.wrongly_free as u64,
            r.wrongly_occupied as u64,
        ]);
        out.extend(records.path_lengths(k).iter().map(|l| l.to_bits()));
    }
    out.extend(run.map().log_odds().iter().map(|l| u64::from(l.to_bits())));
    for trail in run.trails() {
        out.extend(trail.iter().flat_map(|p| [p.x.to_bits(), p.y.to_bits()]));
    }
    out
}

fn config(seed: u64) -> ExploreConfig {
    let mut c = ExploreConfig {
        strategy: StrategyConfig::named("info_gain"),
        seed,
        ..ExploreConfig::default()
    };
    c.robots.count = 3;
    c.robots.lidar.noise_std = 0.02;
    c.robots.lidar.dropout = 0.02;
    c
}

fn run_on(threads: usize, seed: u64) -> (Vec<u64>, throng_explore::Summary) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut run = Exploration::new(&builtin("lobby").unwrap(), &config(seed)).unwrap();
        let summary = run.run().summary;
        (fingerprint(&run), summary)
    })
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_same_run_on_1_2_and_16_threads_is_bitwise_the_same() {
    let (reference, summary) = run_on(1, 3);
    assert!(summary.complete);
    assert!(reference.len() > 10_000);
    for threads in [2, 16, 1] {
        let (f, s) = run_on(threads, 3);
        assert_eq!(s, summary, "{threads} threads");
        assert!(f == reference, "{threads} threads: the runs differ");
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn a_seed_takes_effect_and_only_through_its_streams() {
    let (a, _) = run_on(2, 3);
    let (b, _) = run_on(2, 4);
    assert!(a != b, "the lidar noise follows the seed");
    // Without noise and with a strategy that draws nothing, the seed changes nothing.
    let quiet = |seed| {
        let c = ExploreConfig {
            seed,
            ..ExploreConfig::default()
        };
        let mut run = Exploration::new(&builtin("office").unwrap(), &c).unwrap();
        run.run();
        fingerprint(&run)
    };
    assert!(quiet(1) == quiet(99));
}

#[test]
fn a_stopped_run_stays_stopped() {
    let mut run =
        Exploration::new(&builtin("corridor").unwrap(), &ExploreConfig::default()).unwrap();
    let result = run.run();
    let before = fingerprint(&run);
    for _ in 0..3 {
        assert_eq!(run.step(), StepOutcome::Stopped(result.summary.stop_reason));
    }
    assert!(fingerprint(&run) == before);
    assert_eq!(run.summary(), result.summary);
}
