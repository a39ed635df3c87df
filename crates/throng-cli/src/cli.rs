//! The command line: `throng run`, `throng validate`, `throng view` and `throng bench`.

use crate::error::{CliError, EXIT_OK};
use crate::progress::{human_rate, Progress};
use crate::signals::Signals;
use clap::{Args, Parser, Subcommand};
use std::ffi::OsString;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use throng_sim::output::estimate::{human_bytes, SizeEstimate, SIZE_LIMIT};
use throng_sim::{
    OutputError, OutputOptions, RunError, RunOptions, Simulation, StopReason, Summary,
};

/// Throng: crowd simulation with ORCA collision avoidance.
#[derive(Debug, Parser)]
#[command(name = "throng", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scene: progress on stderr, a summary on stdout, files in the output directory.
    Run(RunArgs),
    /// Load and check a scene without running it, and say what it contains.
    Validate(ValidateArgs),
    /// Measure the speed of the world step on a standard scene or a scene file.
    Bench(crate::bench::BenchArgs),
    /// Write viewer.html for an output directory of `throng run --html`.
    View(ViewArgs),
}

/// Arguments of `throng view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// An output directory of `throng run --html` (it reads view.json and trajectories.csv).
    pub dir: PathBuf,
    /// Largest size of the page's embedded frame data, MB; past it frames, then agents, are
    /// left out (and the page says so).
    #[arg(long, value_name = "MB", default_value_t = 50, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub max_mb: u64,
}

/// The most steps a run may take (`--steps`), and the longest recording interval
/// (`--record-every`).
pub const MAX_STEPS: u64 = 1_000_000_000;

/// The most threads `--threads` accepts; more than 4 × the cores are capped with a warning.
pub const MAX_THREADS: u16 = 1024;

/// How far a run goes and what it records: the options `throng run` and `throng validate`
/// share, so that `validate` refuses whatever `run` would.
#[derive(Debug, Args)]
pub struct RecordArgs {
    /// Stop after at most N steps (replaces the scene's max_steps); 0 to 1000000000.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(0..=MAX_STEPS))]
    pub steps: Option<u64>,
    /// Record every K-th step in the trajectory files (the first and last always); 1 to
    /// 1000000000.
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=MAX_STEPS))]
    pub record_every: u64,
    /// Also write trajectories.sqlite (JuPedSim's format, loadable with PedPy).
    #[arg(long)]
    pub sqlite: bool,
    /// Also write trajectories.svg (a to-scale picture of every path).
    #[arg(long)]
    pub svg: bool,
    /// Also write viewer.html (the run in a self-contained page: playback, plots, details)
    /// and view.json (what `throng view` needs to write it again).
    #[arg(long)]
    pub html: bool,
    /// Run even if the outputs are estimated at more than 20 GiB.
    #[arg(long)]
    pub force: bool,
}

impl RecordArgs {
    /// The optional files asked for.
    pub fn outputs(&self) -> OutputOptions {
        OutputOptions {
            sqlite: self.sqlite,
            svg: self.svg,
            html: self.html,
        }
    }
}

/// Arguments of `throng run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file: .toml, .json, or a SteerSuite test case (.xml).
    pub scene: PathBuf,
    /// Output directory [default: ./out/NAME, NAME being the scene's name]. The run's files
    /// replace the folder's as one set when the run ends; it must hold nothing else.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Threads for the world step [default: one per core]; 1 to 1024, capped at 4 × the
    /// cores. Results do not depend on it.
    #[arg(long, value_name = "T", value_parser = clap::value_parser!(u16).range(1..=MAX_THREADS as i64))]
    pub threads: Option<u16>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Steps, recording and the optional files.
    #[command(flatten)]
    pub record: RecordArgs,
}

/// Arguments of `throng validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Scene file: .toml, .json, or a SteerSuite test case (.xml).
    pub scene: PathBuf,
    /// The run to check: steps, recording and optional files, as for `throng run`.
    #[command(flatten)]
    pub record: RecordArgs,
}

/// `requested` threads, capped at 4 × the available cores with a warning on stderr.
pub fn capped_threads(requested: Option<u16>) -> Option<usize> {
    let requested = usize::from(requested?);
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let most = 4 * cores;
    if requested > most {
        eprintln!(
            "warning: --threads {requested} is more than 4 × the {cores} cores; using {most} \
             (results do not depend on it)"
        );
        Some(most)
    } else {
        Some(requested)
    }
}

/// What a run would write, as one line.
fn describe_estimate(e: &SizeEstimate, outputs: OutputOptions) -> String {
    let mut files = vec![format!("trajectories.csv {}", human_bytes(e.csv))];
    let mut could = Vec::new();
    for (on, flag, file, bytes) in [
        (outputs.sqlite, "--sqlite", "trajectories.sqlite", e.sqlite),
        (outputs.svg, "--svg", "trajectories.svg at most", e.svg),
        (outputs.html, "--html", "viewer.html at most", e.html),
    ] {
        if on {
            files.push(format!("{file} {}", human_bytes(bytes)));
        } else {
            could.push(format!("{flag} {}", human_bytes(bytes)));
        }
    }
    let mut line = format!(
        "outputs: about {} for {} × {} recorded states ({})",
        human_bytes(e.total(outputs)),
        agents(e.agents),
        e.states,
        files.join(", ")
    );
    if !could.is_empty() {
        line.push_str(&format!("; would add: {}", could.join(", ")));
    }
    line.push_str(&format!(
        "; limit without --force {}",
        human_bytes(SIZE_LIMIT)
    ));
    line
}

/// Refuses a run estimated at more than [`SIZE_LIMIT`] unless `force`.
fn check_size(e: &SizeEstimate, record: &RecordArgs) -> Result<(), CliError> {
    let total = e.total(record.outputs());
    if total <= SIZE_LIMIT {
        return Ok(());
    }
    let what = format!(
        "the run would write about {} ({} agents × {} recorded states), more than the limit \
         of {}",
        human_bytes(total),
        e.agents,
        e.states,
        human_bytes(SIZE_LIMIT)
    );
    if record.force {
        eprintln!("warning: {what}; going on (--force)");
        return Ok(());
    }
    Err(CliError::Input(format!(
        "{what}; record fewer states (--record-every K), take fewer steps (--steps N), or pass \
         --force to write it anyway"
    )))
}

/// The run options of `record` with `threads`.
fn run_options(record: &RecordArgs, threads: Option<usize>) -> RunOptions {
    RunOptions {
        steps: record.steps,
        threads,
        record_every: record.record_every,
    }
}

/// Runs the command line `args` (program name first) and returns the exit code. Errors are
/// printed to stderr as `error: …`.
pub fn main_with(args: impl IntoIterator<Item = OsString>) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with code 0; usage errors to stderr with code 2.
            let _ = e.print();
            return e.exit_code();
        }
    };
    let result = match cli.command {
        Command::Run(args) => run(&args),
        Command::Validate(args) => validate(&args),
        Command::Bench(args) => crate::bench::bench(&args),
        Command::View(args) => view(&args),
    };
    match result {
        Ok(()) => EXIT_OK,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}

/// `throng validate`: load and build the scene, estimate what a run would write, print it.
pub fn validate(args: &ValidateArgs) -> Result<(), CliError> {
    let scene = load_scene(&args.scene)?;
    // Building the world is the last check of a scene.
    let sim = Simulation::with_options(&scene, run_options(&args.record, None))?;
    let estimate = SizeEstimate::new(&scene, sim.step_limit(), args.record.record_every);
    check_size(&estimate, &args.record)?;
    say!("{}", scene.describe());
    say!("{}", describe_estimate(&estimate, args.record.outputs()));
    Ok(())
}

/// `throng view`: `viewer.html` from `view.json` and `trajectories.csv`.
pub fn view(args: &ViewArgs) -> Result<(), CliError> {
    use throng_sim::output::html;
    let path = args.dir.join("view.json");
    let text = fs::read_to_string(&path).map_err(|e| {
        CliError::Input(format!(
            "cannot read {}: {e} (it is written by `throng run --html`)",
            path.display()
        ))
    })?;
    let header: throng_view::Header = serde_json::from_str(&text)
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    let budget = throng_view::Budget {
        max_embedded_bytes: usize::try_from(args.max_mb.saturating_mul(1_000_000))
            .unwrap_or(usize::MAX),
        ..throng_view::Budget::DEFAULT
    };
    let recording =
        html::read_trajectories(&args.dir, &header, &budget).map_err(CliError::Input)?;
    let page = html::write_page(&args.dir, &header, &recording, &budget)
        .map_err(|e| CliError::Run(format!("cannot write to {}: {e}", args.dir.display())))?;
    say!("wrote {}", page.display());
    Ok(())
}

/// The default output directory of a scene: `./out/<name>`, with characters that cannot be
/// in a file name replaced by `_`.
pub fn default_out_dir(scene_name: &str) -> PathBuf {
    let name: String = scene_name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    let name = if name.is_empty() || name.chars().all(|c| c == '.') {
        "scene".to_owned()
    } else {
        name
    };
    Path::new("out").join(name)
}

/// Loads a scene file and prints its warnings on stderr: `validate`, `run` and `bench`
/// warn alike.
pub(crate) fn load_scene(path: &Path) -> Result<throng_scene::Scene, CliError> {
    let scene = throng_scene::load(path)?;
    for warning in &scene.warnings {
        eprintln!("warning: {}: {warning}", scene.source.display());
    }
    Ok(scene)
}

/// "1 agent", "2 agents".
fn agents(n: u64) -> String {
    if n == 1 {
        "1 agent".to_owned()
    } else {
        format!("{n} agents")
    }
}

/// `throng run`.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    // From here on Ctrl-C stops the run between two steps instead of killing the process.
    let signals =
        Signals::install().map_err(|e| CliError::Run(format!("cannot handle Ctrl-C: {e}")))?;
    let scene = load_scene(&args.scene)?;
    let options = run_options(&args.record, capped_threads(args.threads));
    let mut sim = Simulation::with_options(&scene, options)?;
    let estimate = SizeEstimate::new(&scene, sim.step_limit(), args.record.record_every);
    check_size(&estimate, &args.record)?;
    // The scene is valid: only now does anything appear on disk.
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_out_dir(&scene.name));
    let flag = signals.flag();
    sim.cancel_when(move || flag.load(Ordering::SeqCst) != 0);
    sim.record_to(&dir, args.record.outputs())
        .map_err(output_error)?;
    let mut progress = Progress::new(!args.quiet, sim.step_limit(), &sim.scene().name);
    // On an error the simulation drops its staging folder, which deletes it.
    let result = sim.run_with(|p| progress.update(p));
    progress.finish();
    let summary = result.map_err(|e| match e {
        RunError::Cancelled { step } => {
            let signal = signals.received().unwrap_or(signal_hook::consts::SIGINT);
            CliError::Interrupted {
                signal,
                message: format!(
                    "interrupted by {} at step {step}: nothing was written, {} is as it was",
                    crate::signals::name(signal),
                    dir.display()
                ),
            }
        }
        RunError::Commit(e) => CliError::Run(format!("cannot write to {}: {e}", dir.display())),
        e => CliError::Run(format!(
            "{e}; the run was stopped and no output was written"
        )),
    })?;
    print_summary(&summary, &dir, sim.written());
    Ok(())
}

/// The command's error for an output folder that cannot be used.
fn output_error(e: OutputError) -> CliError {
    match e {
        OutputError::Refused { .. } => CliError::Input(e.to_string()),
        OutputError::Busy { .. } => CliError::Run(format!(
            "{e}; wait for it to finish, or choose another --out"
        )),
        _ => CliError::Run(e.to_string()),
    }
}

fn opt_step(s: Option<u64>) -> String {
    s.map_or_else(|| "not reached".to_owned(), |s| format!("by step {s}"))
}

fn print_summary(s: &Summary, dir: &Path, written: &[PathBuf]) {
    let spawned = if s.spawned > 0 {
        format!(" ({} spawned)", s.spawned)
    } else {
        String::new()
    };
    let why = match s.stop_reason {
        StopReason::AllArrived => "all arrived".to_owned(),
        StopReason::AllSettled => format!(
            "all settled (every agent with a goal arrived; {} never had one to reach)",
            s.agents - s.arrived.min(s.agents)
        ),
        StopReason::MaxSteps => "max_steps reached".to_owned(),
        StopReason::StepLimit => "--steps limit reached".to_owned(),
    };
    say!(
        "{}: {}{spawned}, {} steps ({:.2} s simulated), stopped: {why}",
        s.scene,
        agents(s.agents as u64),
        s.steps,
        s.sim_time
    );
    say!(
        "arrived {}/{}; 50 % {}, 90 % {}, 100 % {}",
        s.arrived,
        s.agents,
        opt_step(s.arrival_step_50),
        opt_step(s.arrival_step_90),
        opt_step(s.arrival_step_100)
    );
    if s.stalled > 0 {
        say!(
            "{} of {} stalled at some point (no progress towards the goal for a while)",
            s.stalled,
            agents(s.agents as u64)
        );
    }
    if s.nav_over_budget > 0 {
        say!(
            "warning: {} flow-field agents followed the roadmap instead: their fields did not \
             fit in the navigation memory budget (peak {:.0} MiB; raise [simulation] \
             nav_memory_mib, or give agents fewer distinct goals)",
            s.nav_over_budget,
            s.nav_cache_peak_bytes as f64 / f64::from(1 << 20)
        );
    }
    if let (Some(t), Some(r)) = (s.mean_time_to_goal, s.mean_path_length_ratio) {
        say!("mean time to goal {t:.2} s, mean path length ratio {r:.4}");
    }
    if s.removed > 0 {
        let flow = s
            .flow
            .map_or_else(String::new, |f| format!(", flow {f:.3} agents/s"));
        say!("{} left through exits{flow}", s.removed);
    }
    let sep = s
        .min_separation
        .map_or_else(|| "n/a".to_owned(), |m| format!("{m:.4} m"));
    say!(
        "min separation {sep}, max penetration {:.2} %, {} collisions, {} agents inside obstacles",
        100.0 * s.max_penetration_ratio,
        s.collisions,
        s.agents_inside_obstacle
    );
    say!(
        "{:.3} s wall on {} threads, {} agent-steps/s",
        s.wall_seconds,
        s.threads,
        human_rate(s.agent_steps_per_second)
    );
    let names: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    say!("wrote {}: {}", dir.display(), names.join(", "));
}
