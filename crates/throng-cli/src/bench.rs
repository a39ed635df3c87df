//! `throng bench`: how fast the world step is, on a standard scene or a scene file.
//!
//! The scene is built, stepped `--warmup` times, then `--steps` more steps are timed one by
//! one. Only [`throng_core::World::step`] is timed; setting preferred velocities happens
//! between the timed sections. A scene file runs as `throng run` runs it, through a
//! [`Simulation`] with its navigator and spawners (and its stop rule: a scene whose agents have
//! all arrived stops, and the report says how many steps were timed), but writing nothing.
//! Reported:
//!
//! - ms per step: median, minimum, maximum (and mean) over the timed steps;
//! - agent-steps per second: agents stepped over the timed steps / total timed seconds;
//! - peak memory per agent: the growth of the process's peak resident set (`VmHWM` in
//!   `/proc/self/status`, Linux only) from just before the scene is built to the end of the
//!   run, divided by the most agents the world held during the timed steps. It includes everything the run allocated (the
//!   world, its neighbour index and per-thread scratch, the benchmark's goals), but not the
//!   program itself or memory the process had touched before; for a small scene it is
//!   dominated by fixed costs and says little.
//!
//! Standard scenes: `ring` and `dense` from `throng_sim::bench_scenes`.
//!
//! Counts are bounded: `--agents` 1 to 10 000 000, `--steps` 1 to 1 000 000, `--warmup` 0 to
//! 1 000 000, `--threads` 1 to 1024 (capped at 4 × the cores).

use crate::error::CliError;
use crate::progress::human_rate;
use clap::Args;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;
use throng_core::World;
use throng_sim::bench_scenes::{self, BenchScene, RING_WARMUP};
use throng_sim::{RunOptions, Simulation};

/// The most agents `--agents` accepts.
pub const MAX_AGENTS: u64 = 10_000_000;
/// The most steps `--steps` and `--warmup` accept.
pub const MAX_BENCH_STEPS: u64 = 1_000_000;

/// Arguments of `throng bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// `ring`, `dense`, or a scene file (.toml, .json, .xml), run with its navigator and
    /// spawners.
    #[arg(long, default_value = "ring", value_name = "ring|dense|FILE")]
    pub scene: String,
    /// Agents in a standard scene (ignored for a scene file); 1 to 10000000.
    #[arg(long, default_value_t = 10_000, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=MAX_AGENTS))]
    pub agents: u64,
    /// Steps to time; 1 to 1000000.
    #[arg(long, default_value_t = 100, value_name = "S", value_parser = clap::value_parser!(u64).range(1..=MAX_BENCH_STEPS))]
    pub steps: u64,
    /// Steps before timing starts; 0 to 1000000.
    #[arg(long, default_value_t = RING_WARMUP, value_name = "W", value_parser = clap::value_parser!(u64).range(0..=MAX_BENCH_STEPS))]
    pub warmup: u64,
    /// Threads [default: one per core]; 1 to 1024, capped at 4 × the cores.
    #[arg(long, value_name = "T", value_parser = clap::value_parser!(u16).range(1..=crate::cli::MAX_THREADS as i64))]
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
    /// The most agents in the world during the timed steps (for a standard scene, all of
    /// them throughout).
    pub agents: usize,
    /// Threads of the pool.
    pub threads: usize,
    /// Untimed steps before.
    pub warmup: u64,
    /// Timed steps (fewer than asked when a scene file's run stopped first).
    pub steps: u64,
    /// Why a scene file's run stopped before the timed steps were done, if it did.
    pub stopped_early: Option<String>,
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

enum Subject {
    Standard(Box<BenchScene>),
    /// A scene file, run as `throng run` runs it.
    File(Box<Simulation>),
}

/// One timed step.
struct Stepped {
    /// Time in the world's step, s.
    seconds: f64,
    /// Agents stepped.
    agents: usize,
    /// Why the run stopped, if it did with this step.
    stopped: Option<throng_sim::StopReason>,
}

impl Subject {
    fn world(&self) -> &World {
        match self {
            Subject::Standard(s) => &s.world,
            Subject::File(f) => f.world(),
        }
    }

    /// Sets preferred velocities (and for a scene file spawns, navigates and measures),
    /// untimed; then times one step of the world.
    fn step(&mut self) -> Result<Stepped, CliError> {
        match self {
            Subject::Standard(s) => {
                s.set_pref_velocities()
                    .map_err(|e| CliError::Run(e.to_string()))?;
                let agents = s.world.len();
                let t = Instant::now();
                s.world.step();
                Ok(Stepped {
                    seconds: t.elapsed().as_secs_f64(),
                    agents,
                    stopped: None,
                })
            }
            Subject::File(sim) => {
                let before = sim.progress();
                let stopped = sim
                    .step()
                    .map_err(|e| CliError::Run(format!("the scene's run failed: {e}")))?;
                let after = sim.progress();
                Ok(Stepped {
                    seconds: after.step_seconds - before.step_seconds,
                    agents: usize::try_from(after.agent_steps - before.agent_steps)
                        .unwrap_or(usize::MAX),
                    stopped,
                })
            }
        }
    }
}

/// `all_arrived`, `max_steps`, … as in `summary.json`.
fn reason_name(reason: throng_sim::StopReason) -> String {
    serde_json::to_value(reason)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_else(|| format!("{reason:?}"))
}

/// The scene named by `--scene`.
fn subject(args: &BenchArgs) -> Result<(String, Subject), CliError> {
    let n = args.agents as usize;
    let build_error = |e: bench_scenes::BenchSceneError| CliError::Run(e.to_string());
    Ok(match args.scene.as_str() {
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
        file if Path::new(file).extension().is_none() => {
            return Err(CliError::Input(format!(
                "no standard scene is called `{file}`: use ring, dense, or a scene file \
                 (.toml, .json, .xml)"
            )))
        }
        file => {
            let scene = crate::cli::load_scene(Path::new(file))?;
            let options = RunOptions {
                steps: Some(args.warmup.saturating_add(args.steps)),
                // The benchmark's own pool, installed around the whole measurement.
                threads: None,
                record_every: 1,
            };
            let sim = Simulation::with_options(&scene, options)?;
            (scene.name.clone(), Subject::File(Box::new(sim)))
        }
    })
}

/// Runs the benchmark and returns its report.
pub fn measure(args: &BenchArgs) -> Result<BenchReport, CliError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = crate::cli::capped_threads(args.threads) {
        pool = pool.num_threads(t);
    }
    let pool = pool
        .build()
        .map_err(|e| CliError::Run(format!("cannot start the thread pool: {e}")))?;
    pool.install(|| {
        let before = peak_rss_kib();
        let (name, mut subject) = subject(args)?;
        for w in 0..args.warmup {
            if let Some(reason) = subject.step()?.stopped {
                return Err(CliError::Input(format!(
                    "the scene stopped ({}) after {} of {} warm-up steps: nothing was left \
                     to time; ask for fewer --warmup steps",
                    reason_name(reason),
                    w + 1,
                    args.warmup
                )));
            }
        }
        let mut agents = subject.world().len();
        let mut seconds = Vec::with_capacity(args.steps as usize);
        let mut agent_steps = 0u64;
        let mut stopped_early = None;
        for _ in 0..args.steps {
            let step = subject.step()?;
            agent_steps += step.agents as u64;
            agents = agents.max(step.agents);
            seconds.push(step.seconds);
            if let Some(reason) = step.stopped {
                if (seconds.len() as u64) < args.steps {
                    stopped_early = Some(reason_name(reason));
                }
                break;
            }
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
            steps: seconds.len() as u64,
            stopped_early,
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
    let memory = match (r.peak_memory_bytes_per_agent, r.vm_hwm_after_kib) {
        (Some(b), _) => format!("{b:.0} bytes/agent"),
        (None, Some(_)) => "n/a (no agents)".to_owned(),
        (None, None) => "n/a (no VmHWM in /proc/self/status)".to_owned(),
    };
    let stopped = r.stopped_early.as_ref().map_or_else(String::new, |why| {
        format!("\nthe scene stopped ({why}) after {} timed steps", r.steps)
    });
    format!(
        "scene {} · {} agents · {} threads · {} steps timed after {} warm-up\n\
         {:<24}{:>10}{:>10}{:>10}{:>10}\n\
         {:<24}{:>10.3}{:>10.3}{:>10.3}{:>10.3}\n\
         {:<24}{:>10}\n\
         {:<24}{:>10}{stopped}\n",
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
