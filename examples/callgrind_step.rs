//! Steps one benchmark scene (see `throng_sim::bench_scenes`) a few times on one thread,
//! inside a function of its own, so that callgrind can count the instructions of the steps
//! alone: an A/B figure that other work on a shared machine does not disturb.
//!
//! ```sh
//! cargo build --release --example callgrind_step
//! valgrind --tool=callgrind --toggle-collect='callgrind_step::measured' \
//!     target/release/examples/callgrind_step dense 10000 throng 3
//! ```
//!
//! Arguments: scene (`dense` or `ring`), agents, mode (`throng` or `rvo2`), steps. Prints a
//! hash of the final positions, so that two builds can also be checked for equal results.

use throng::core::{StepParams, World};
use throng_sim::bench_scenes;

/// The steps callgrind measures.
#[inline(never)]
fn measured(world: &mut World, steps: u32) {
    for _ in 0..steps {
        world.step();
    }
}

fn main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or(default.to_string());
    let (scene, agents, mode) = (arg(0, "dense"), arg(1, "10000").parse()?, arg(2, "throng"));
    let steps: u32 = arg(3, "3").parse()?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    pool.install(|| -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
        let mut s = match scene.as_str() {
            "ring" => bench_scenes::ring(agents)?,
            _ => bench_scenes::dense(agents, 1)?,
        };
        if mode == "rvo2" {
            s.world
                .set_step_params(StepParams::rvo2(bench_scenes::TIME_STEP))?;
        }
        s.advance(bench_scenes::RING_WARMUP)?;
        s.set_pref_velocities()?;
        let mut world = s.world.clone();
        measured(&mut world, steps);
        let hash = world.positions().iter().fold(0u64, |h, p| {
            h.rotate_left(5) ^ (p.x.to_bits() as u64) ^ ((p.y.to_bits() as u64) << 32)
        });
        println!("{hash:016x}");
        Ok(())
    })?;
    Ok(())
}
