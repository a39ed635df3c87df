//! A live level, as a game drives Throng: a room split by a wall with a door that opens and
//! closes, a spawner at the west entrance, despawning at the east exit, a locked player
//! walking a patrol that the crowd gives way to, navigation events printed as they happen,
//! and a snapshot saved and restored mid-run (checked to carry on bitwise as the run that
//! never stopped).
//!
//! `cargo run --release --example live_level`

use throng::core::glam::Vec2;
use throng::core::{AgentHandle, AgentParams, ObstacleHandle, ObstacleKind, StepParams, World};
use throng::nav::{
    AgentPlan, Goal, NavEvents, Navigation, Navigator, NavigatorSnapshot, OnArrival,
};

/// Frames of 0.1 s.
const FRAMES: u64 = 900;
/// The door opens for 15 s, then closes for 15 s.
const DOOR_PERIOD: u64 = 150;
/// The frame at which the game saves, and a second copy is restored from the save.
const SAVE_AT: u64 = 400;

/// The level: its world, navigator, door and player.
struct Level {
    world: World,
    nav: Navigator,
    door: ObstacleHandle,
    player: AgentHandle,
}

/// The door's outline: closing the gap in the wall (x = 0, y from −1 to 1), or slid north
/// into the wall's thickness when open.
fn door(open: bool) -> [Vec2; 4] {
    let y = if open { 1.8 } else { -1.0 };
    [
        Vec2::new(-0.2, y),
        Vec2::new(0.2, y),
        Vec2::new(0.2, y + 2.0),
        Vec2::new(-0.2, y + 2.0),
    ]
}

fn build() -> Result<Level, Box<dyn std::error::Error>> {
    let mut world = World::new(StepParams {
        time_step: 0.1,
        ..StepParams::default()
    })?;
    world.set_agent_defaults(AgentParams {
        radius: 0.3,
        max_speed: 1.6,
        neighbor_dist: 4.0,
        max_neighbors: 10,
        time_horizon: 2.0,
        time_horizon_obst: 1.0,
        ..Default::default()
    })?;
    // The room, 24 × 12 m, with openings west and east left to the spawner and the exit.
    let room = [
        Vec2::new(-12.0, -6.0),
        Vec2::new(-12.0, 6.0),
        Vec2::new(12.0, 6.0),
        Vec2::new(12.0, -6.0),
    ];
    world.add_obstacle(&room, ObstacleKind::Boundary)?;
    // The dividing wall, with a 2 m gap at y ∈ [−1, 1] that the door closes, and a second,
    // longer way round through a gap at its south end.
    for (lo, hi) in [(-4.5, -1.0), (1.0, 6.0)] {
        let wall = [
            Vec2::new(-0.2, lo),
            Vec2::new(0.2, lo),
            Vec2::new(0.2, hi),
            Vec2::new(-0.2, hi),
        ];
        world.add_obstacle(&wall, ObstacleKind::Solid)?;
    }
    let door = world.add_obstacle(&door(false), ObstacleKind::Solid)?;
    // The player: locked, so it never yields and the crowd takes all of the avoidance.
    let player = world.add_agent_with(
        Vec2::new(6.0, 4.0),
        &AgentParams {
            locked: true,
            radius: 0.4,
            ..*world.agent_defaults()
        },
    )?;
    let nav = Navigator::new();
    Ok(Level {
        world,
        nav,
        door,
        player,
    })
}

/// One frame of the game: open or close the door, spawn, steer the player, navigate, step.
/// Returns the frame's events.
fn frame(level: &mut Level, frame: u64) -> Result<NavEvents, Box<dyn std::error::Error>> {
    let Level {
        world,
        nav,
        door: door_handle,
        player,
    } = level;
    if frame.is_multiple_of(DOOR_PERIOD) {
        let open = (frame / DOOR_PERIOD) % 2 == 1;
        world.set_obstacle_vertices(*door_handle, &door(open))?;
    }
    // A visitor every second at the west entrance, heading for the east exit.
    if frame.is_multiple_of(10) {
        let y = ((frame / 10) % 7) as f32 - 3.0;
        let visitor = world.add_agent(Vec2::new(-11.0, y))?;
        nav.set_plan(
            visitor,
            AgentPlan {
                goals: vec![Goal::Rect {
                    min: Vec2::new(10.5, -5.0),
                    max: Vec2::new(12.0, 5.0),
                }],
                on_arrival: OnArrival::Remove,
                navigation: Navigation::Roadmap,
                pref_speed: 1.3,
                goal_radius: 0.3,
            },
        );
    }
    // The player walks a north–south patrol east of the wall, whatever is in its way.
    let t = frame as f32 * 0.1;
    let heading = if ((t / 8.0) as u64).is_multiple_of(2) {
        -1.0
    } else {
        1.0
    };
    world.set_pref_velocity(*player, Vec2::new(0.0, heading))?;
    let mut events = NavEvents::default();
    nav.update(world, &mut events);
    world.step();
    Ok(events)
}

/// Positions and velocities, as bits.
fn state(world: &World) -> Vec<[u32; 4]> {
    world
        .positions()
        .iter()
        .zip(world.velocities())
        .map(|(p, v)| [p.x.to_bits(), p.y.to_bits(), v.x.to_bits(), v.y.to_bits()])
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut level = build()?;
    let mut saved: Option<(String, String)> = None;
    let mut left = 0;
    for f in 0..FRAMES {
        if f == SAVE_AT {
            let world = serde_json::to_string(&level.world)?;
            let nav = serde_json::to_string(&level.nav.snapshot())?;
            println!(
                "step {f}: saved {} agents ({} KB of JSON)",
                level.world.len(),
                (world.len() + nav.len()) / 1024
            );
            saved = Some((world, nav));
        }
        let events = frame(&mut level, f)?;
        left += events.removed.len();
        for agent in &events.stalled {
            println!("step {}: {agent} stalled (door closed?)", events.step);
        }
        if !events.removed.is_empty() {
            println!(
                "step {}: {} left by the east exit ({left} so far)",
                events.step,
                events.removed.len()
            );
        }
        if f.is_multiple_of(DOOR_PERIOD) {
            let open = (f / DOOR_PERIOD) % 2 == 1;
            println!(
                "step {f}: the door {}",
                if open { "opens" } else { "closes" }
            );
        }
    }
    let player = level.world.position(level.player)?;
    println!(
        "after {FRAMES} steps: {} agents in the level, {left} left, player at ({:.2}, {:.2})",
        level.world.len(),
        player.x,
        player.y
    );
    // The restored copy, run from the save to the end, must be the run that never stopped.
    let (world, nav) = saved.ok_or("no save")?;
    let world: World = serde_json::from_str(&world)?;
    let nav: NavigatorSnapshot = serde_json::from_str(&nav)?;
    let nav = Navigator::restore(nav, &world)?;
    let mut copy = Level {
        world,
        nav,
        door: level.door,
        player: level.player,
    };
    for f in SAVE_AT..FRAMES {
        frame(&mut copy, f)?;
    }
    if state(&copy.world) != state(&level.world) {
        return Err("the restored run differs from the one that never stopped".into());
    }
    println!("the run restored at step {SAVE_AT} ends bitwise as the one that never stopped");
    Ok(())
}
