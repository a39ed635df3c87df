//! The README's "Use the engine" example: load a scene file and run it to its end, with its
//! spawners, stop rule and metrics.
//!
//! `cargo run --release --example run_scene [SCENE]` (default `scenes/evacuation.toml`).

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenes/evacuation.toml".to_owned());
    let scene = throng::scene::load(&path)?;
    let mut sim = throng::sim::Simulation::new(&scene)?;
    let summary = sim.run()?;
    println!(
        "{} of {} arrived in {} steps",
        summary.arrived, summary.agents, summary.steps
    );
    Ok(())
}
