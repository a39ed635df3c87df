//! `throng bench`: how fast the world step is, on a standard scene or a scene file.
//!
//! The scene is built, stepped `--warmup` times, then `--steps` more steps are timed one by
//! one. Only [`World::step`] is timed; setting preferred velocities (the navigator, for a scene
//! file) happens between the timed sections. Reported:
//!
//! - ms per step: median, minimum, maximum (and mean) over the timed steps;
//! - agent-steps per second: agents stepped over the timed steps / total timed seconds;
//! - peak memory per agent: the growth of the process's peak resident set (`VmHWM` in
//!   `/proc/self/status`, Linux only) from just before the scene is built to the end of the
//!   run, divided by the number of agents. It includes everything the run allocated (the
//!   world, its neighbour index and per-thread scratch, the benchmark's goals), but not the
//!   program itself or memory the process had touched before; for a small scene it is
//!   dominated by fixed costs and says little.
//!
//! Standard scenes: `ring` and `dense` from `throng_sim::bench_scenes`.

use crate::error::CliError;
use crate::progress::human_rate;
use clap::Args;
use serde::Serialize;
use std::time::Instant;
use throng_core::World;
use throng_nav::{NavEvents, Navigator};
use throng_sim::bench_scenes::{self, BenchScene, RING_WARMUP};

/// Arguments of `throng bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// `ring`, `dense`, or a scene file (.toml, .json, .xml).
    #[arg(long, default_value = "ring", value_name = "ring|dense|FILE")]
    pub scene: String,
    /// Agents in a standard scene (ignored for a scene file).
    #[arg(long, default_value_t = 10_000, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    pub agents: u64,
    /// Steps to time.
    #[arg(long, default_value_t = 100, value_name = "S", value_parser = clap::value_parser!(u64).range(1..))]
    pub steps: u64,
    /// Steps before timing starts.
    #[arg(long, default_value_t = RING_WARMUP, value_name = "W")]
    pub warmup: u64,
    /// Threads [default: one per core].
    #[arg(long, value_name = "T", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Seed of the dense scene's jitter.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print the result as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Step times in milliseconds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepTimes {
    /// Median, ms.
    pub median: f64,
    /// Fastest step, ms.
    pub min: f64,
    /// Slowest step, ms.
    pub max: f64,
    /// Mean, ms.
    pub mean: f64,
}

impl StepTimes {
    /// Statistics of `seconds` (one entry per step); `None` when empty.
    pub fn from_seconds(seconds: &[f64]) -> Option<Self> {
        if seconds.is_empty() {
            return None;
        }
        let mut ms: Vec<f64> = seconds.iter().map(|s| s * 1e3).collect();
        ms.sort_by(f64::total_cmp);
        let n = ms.len();
        let median = if n % 2 == 1 {
            ms[n / 2]
        } else {
            0.5 * (ms[n / 2 - 1] + ms[n / 2])
        };
        Some(StepTimes {
            median,
            min: ms[0],
            max: ms[n - 1],
            mean: ms.iter().sum::<f64>() / n as f64,
        })
    }
}

/// The result of `throng bench`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchReport {
    /// `ring`, `dense` or the scene's name.
    pub scene: String,
    /// Agents at the start of the timed steps.
    pub agents: usize,
    /// Threads of the pool.
    pub threads: usize,
    /// Untimed steps before.
    pub warmup: u64,
    /// Timed steps.
    pub steps: u64,
    /// Time per step.
    pub ms_per_step: StepTimes,
    /// Agents stepped / timed seconds.
    pub agent_steps_per_second: f64,
    /// Growth of peak resident memory per agent, bytes (`null` where `/proc` is missing).
    pub peak_memory_bytes_per_agent: Option<f64>,
    /// Peak resident memory before the scene was built, KiB.
    pub vm_hwm_before_kib: Option<u64>,
    /// Peak resident memory at the end, KiB.
    pub vm_hwm_after_kib: Option<u64>,
}

/// The process's peak resident set size so far, KiB (`VmHWM` of `/proc/self/status`).
pub fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
}

/// A scene file's world and what steers it.
struct FileSubject {
    world: World,
    navigator: Navigator,
    events: NavEvents,
}

enum Subject {
    Standard(Box<BenchScene>),
    File(Box<FileSubject>),
}

impl Subject {
    fn world(&self) -> &World {
        match self {
            Subject::Standard(s) => &s.world,
            Subject::File(f) => &f.world,
        }
    }

    /// Sets preferred velocities, untimed; then times one step (s).
    fn step(&mut self) -> Result<f64, CliError> {
        let world = match self {
            Subject::Standard(s) => {
                s.set_pref_velocities()
                    .map_err(|e| CliError::Run(e.to_string()))?;
                &mut s.world
            }
            Subject::File(f) => {
                f.events.clear();
                f.navigator.update(&mut f.world, &mut f.events);
                &mut f.world
            }
        };
        let t = Instant::now();
        world.step();
        Ok(t.elapsed().as_secs_f64())
    }
}

/// Runs the benchmark and returns its report.
pub fn measure(args: &BenchArgs) -> Result<BenchReport, CliError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        pool = pool.num_threads(t.into());
    }
    let pool = pool
        .build()
        .map_err(|e| CliError::Run(format!("cannot start the thread pool: {e}")))?;
    pool.install(|| {
        let before = peak_rss_kib();
        let n = args.agents as usize;
        let build_error = |e: bench_scenes::BenchSceneError| CliError::Run(e.to_string());
        let (name, mut subject) = match args.scene.as_str() {
            "ring" => (
                "ring".to_owned(),
                Subject::Standard(Box::new(bench_scenes::ring(n).map_err(build_error)?)),
            ),
            "dense" => (
                "dense".to_owned(),
                Subject::Standard(Box::new(
                    bench_scenes::dense(n, args.seed).map_err(build_error)?,
                )),
            ),
            file => {
                let scene = throng_scene::load(file)?;
                let (world, _, navigator) = scene.build_world()?;
                (
                    scene.name.clone(),
                    Subject::File(Box::new(FileSubject {
                        world,
                        navigator,
                        events: NavEvents::default(),
                    })),
                )
            }
        };
        for _ in 0..args.warmup {
            subject.step()?;
        }
        let agents = subject.world().len();
        let mut seconds = Vec::with_capacity(args.steps as usize);
        let mut agent_steps = 0u64;
        for _ in 0..args.steps {
            agent_steps += subject.world().len() as u64;
            seconds.push(subject.step()?);
        }
        let after = peak_rss_kib();
        let total: f64 = seconds.iter().sum();
        let ms_per_step = StepTimes::from_seconds(&seconds)
            .ok_or_else(|| CliError::Input("--steps must be at least 1".to_owned()))?;
        let peak = match (before, after) {
            (Some(b), Some(a)) if agents > 0 => {
                Some(a.saturating_sub(b) as f64 * 1024.0 / agents as f64)
            }
            _ => None,
        };
        Ok(BenchReport {
            scene: name,
            agents,
            threads: rayon::current_num_threads(),
            warmup: args.warmup,
            steps: args.steps,
            ms_per_step,
            agent_steps_per_second: if total > 0.0 {
                agent_steps as f64 / total
            } else {
                0.0
            },
            peak_memory_bytes_per_agent: peak,
            vm_hwm_before_kib: before,
            vm_hwm_after_kib: after,
        })
    })
}

/// The report as a small table.
pub fn format_table(r: &BenchReport) -> String {
    let memory = r.peak_memory_bytes_per_agent.map_or_else(
        || "n/a (no /proc/self/status)".to_owned(),
        |b| format!("{b:.0} bytes/agent"),
    );
    format!(
        "scene {} · {} agents · {} threads · {} steps timed after {} warm-up\n\
         {:<24}{:>10}{:>10}{:>10}{:>10}\n\
         {:<24}{:>10.3}{:>10.3}{:>10.3}{:>10.3}\n\
         {:<24}{:>10}\n\
         {:<24}{:>10}\n",
        r.scene,
        r.agents,
        r.threads,
        r.steps,
        r.warmup,
        "",
        "median",
        "min",
        "max",
        "mean",
        "ms per step",
        r.ms_per_step.median,
        r.ms_per_step.min,
        r.ms_per_step.max,
        r.ms_per_step.mean,
        "agent-steps per second",
        human_rate(r.agent_steps_per_second),
        "peak memory",
        memory,
    )
}

/// `throng bench`.
pub fn bench(args: &BenchArgs) -> Result<(), CliError> {
    let report = measure(args)?;
    if args.json {
        let text = serde_json::to_string_pretty(&report)
            .map_err(|e| CliError::Run(format!("cannot format the report: {e}")))?;
        say!("{text}");
    } else {
        say!("{}", format_table(&report).trim_end());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_time_statistics() {
        let t = StepTimes::from_seconds(&[0.003, 0.001, 0.002, 0.010]).unwrap();
        assert!((t.median - 2.5).abs() < 1e-9);
        assert!((t.min - 1.0).abs() < 1e-9);
        assert!((t.max - 10.0).abs() < 1e-9);
        assert!((t.mean - 4.0).abs() < 1e-9);
        assert!(StepTimes::from_seconds(&[]).is_none());
    }

    #[test]
    fn peak_memory_is_read_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(peak_rss_kib().unwrap() > 0);
        }
    }
}
