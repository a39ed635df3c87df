//! The command line: `throng run`, `throng validate`, `throng view` and `throng bench`.

use crate::error::{CliError, EXIT_OK};
use crate::progress::{human_rate, Progress};
use clap::{Args, Parser, Subcommand};
use std::ffi::OsString;
use std::fs;
use std::path::{Path, PathBuf};
use throng_sim::{OutputOptions, RunError, RunOptions, Simulation, StopReason, Summary};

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

/// Arguments of `throng run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file: .toml, .json, or a SteerSuite test case (.xml).
    pub scene: PathBuf,
    /// Output directory [default: ./out/NAME, NAME being the scene's name].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Stop after at most N steps (replaces the scene's max_steps).
    #[arg(long, value_name = "N")]
    pub steps: Option<u64>,
    /// Threads for the world step [default: one per core]. Results do not depend on it.
    #[arg(long, value_name = "T", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Record every K-th step in the trajectory files (the first and last always).
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub record_every: u64,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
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
}

/// Arguments of `throng validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Scene file: .toml, .json, or a SteerSuite test case (.xml).
    pub scene: PathBuf,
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

/// `throng validate`: load and build the scene, print what it contains.
pub fn validate(args: &ValidateArgs) -> Result<(), CliError> {
    let scene = throng_scene::load(&args.scene)?;
    // Building the world is the last check of a scene.
    Simulation::new(&scene)?;
    say!("{}", scene.describe());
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

/// `throng run`.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let scene = throng_scene::load(&args.scene)?;
    for warning in &scene.warnings {
        eprintln!("warning: {}: {warning}", scene.source.display());
    }
    let options = RunOptions {
        steps: args.steps,
        threads: args.threads.map(usize::from),
        record_every: args.record_every,
    };
    let mut sim = Simulation::with_options(&scene, options)?;
    // The scene is valid: only now does anything appear on disk.
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_out_dir(&scene.name));
    let existed = dir.is_dir();
    fs::create_dir_all(&dir).map_err(|e| {
        CliError::Run(format!(
            "cannot create output directory {}: {e}",
            dir.display()
        ))
    })?;
    let result = run_into(&mut sim, args, &dir);
    if result.is_err() && !existed {
        // Leave nothing behind: the files were never put in place; drop the empty directory.
        let _ = fs::remove_dir(&dir);
    }
    let summary = result?;
    print_summary(&summary, &dir, sim.written());
    Ok(())
}

fn run_into(sim: &mut Simulation, args: &RunArgs, dir: &Path) -> Result<Summary, CliError> {
    let outputs = OutputOptions {
        sqlite: args.sqlite,
        svg: args.svg,
        html: args.html,
    };
    let io_error = |e: &dyn std::fmt::Display| {
        CliError::Run(format!("cannot write to {}: {e}", dir.display()))
    };
    sim.record_to(dir, outputs).map_err(|e| io_error(&e))?;
    let mut progress = Progress::new(!args.quiet, sim.step_limit(), &sim.scene().name);
    // On an error the simulation drops its unfinished files, which deletes them.
    let result = sim.run_with(|p| progress.update(p));
    progress.finish();
    result.map_err(|e| match e {
        RunError::Commit(e) => io_error(&e),
        e => CliError::Run(format!(
            "{e}; the run was stopped and no output was written"
        )),
    })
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
        "{}: {} agents{spawned}, {} steps ({:.2} s simulated), stopped: {why}",
        s.scene,
        s.agents,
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
            "{} of {} agents stalled at some point (no progress towards the goal for a while)",
            s.stalled,
            s.agents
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
