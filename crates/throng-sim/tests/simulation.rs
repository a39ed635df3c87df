//! The simulation's contract: one world step per `step`, the same run however it is driven,
//! a stopped run that stays stopped, files that hold every recorded state, and a world that
//! can be changed between steps.

mod common;

use common::*;
use throng_core::glam::Vec2;
use throng_sim::{OutputOptions, RunOptions, Simulation, StopReason, Summary};

/// The summary without its wall-clock figures, which differ from run to run.
fn untimed(s: &Summary) -> Summary {
    Summary {
        wall_seconds: 0.0,
        step_seconds: 0.0,
        agent_steps_per_second: 0.0,
        ..s.clone()
    }
}

#[test]
fn stepping_one_at_a_time_is_running_to_the_end() {
    let scene = shared("spawn_exit.toml");
    let frames = Frames::default();
    let mut run = Simulation::new(&scene).unwrap();
    run.add_sink(Box::new(frames.clone()));
    let ran = run.run().unwrap();
    let ran_frames = frames.take();

    let mut stepped = Simulation::new(&scene).unwrap();
    stepped.add_sink(Box::new(frames.clone()));
    let mut calls = 0;
    while stepped.step().unwrap().is_none() {
        calls += 1;
    }
    calls += 1;
    assert_eq!(calls, ran.steps, "one world step per call");
    assert_eq!(frames.take(), ran_frames);
    assert_eq!(stepped.agents(), run.agents());
    assert_eq!(untimed(stepped.summary().unwrap()), untimed(&ran));
    // The scene's spawner and exit did their work.
    assert_eq!((ran.spawned, ran.removed), (30, 31));
    assert_eq!(ran.stop_reason, StopReason::AllArrived);
}

#[test]
fn a_step_limit_stops_the_run_in_that_state() {
    let scene = shared("spawn_exit.toml");
    let options = RunOptions {
        steps: Some(5),
        ..RunOptions::default()
    };
    let mut sim = Simulation::with_options(&scene, options).unwrap();
    assert_eq!(sim.step_limit(), 5);
    for k in 1..5 {
        assert_eq!(sim.step().unwrap(), None);
        assert_eq!(sim.world().steps(), k);
        assert!(sim.summary().is_none(), "no summary before the run stops");
    }
    assert_eq!(sim.step().unwrap(), Some(StopReason::StepLimit));
    assert_eq!(sim.world().steps(), 5);
    assert_eq!(sim.summary().unwrap().steps, 5);
}

#[test]
fn a_stopped_run_stays_stopped() {
    let scene = shipped("head_on.toml");
    let mut sim = Simulation::new(&scene).unwrap();
    let first = sim.run().unwrap();
    assert_eq!(first.stop_reason, StopReason::AllArrived);
    let positions = sim.world().positions().to_vec();
    assert_eq!(sim.step().unwrap(), Some(StopReason::AllArrived));
    assert_eq!(sim.run().unwrap(), first);
    assert_eq!(sim.world().steps(), first.steps);
    assert_eq!(sim.world().positions(), positions.as_slice());
}

#[test]
fn the_observer_hears_of_every_step() {
    let scene = shipped("head_on.toml");
    let mut sim = Simulation::new(&scene).unwrap();
    let mut seen = Vec::new();
    let summary = sim.run_with(|p| seen.push(*p)).unwrap();
    assert_eq!(seen.len() as u64, summary.steps);
    let steps: Vec<u64> = seen.iter().map(|p| p.step).collect();
    assert_eq!(steps, (1..=summary.steps).collect::<Vec<_>>());
    let last = seen.last().unwrap();
    assert_eq!((last.arrived, last.agents), (2, 2));
    assert_eq!(last.agent_steps, summary.agent_steps);
    assert_eq!(last.limit, 1000);
}

#[test]
fn recorded_files_hold_every_recorded_state_and_the_summary_comes_last() {
    let scene = shared("spawn_exit.toml");
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("new/out");
    let options = RunOptions {
        record_every: 4,
        ..RunOptions::default()
    };
    let mut sim = Simulation::with_options(&scene, options).unwrap();
    let outputs = OutputOptions {
        svg: true,
        ..OutputOptions::default()
    };
    sim.record_to(&dir, outputs).unwrap();
    let frames = Frames::default();
    sim.add_sink(Box::new(frames.clone()));
    let summary = sim.run().unwrap();
    let names: Vec<String> = sim
        .written()
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        ["trajectories.csv", "trajectories.svg", "summary.json"]
    );
    let frames = frames.take();
    // Every 4th state and the last one.
    let steps: Vec<u64> = frames.iter().map(|f| f.0).collect();
    let mut expected: Vec<u64> = (0..=summary.steps).step_by(4).collect();
    if !summary.steps.is_multiple_of(4) {
        expected.push(summary.steps);
    }
    assert_eq!(steps, expected);
    let csv = std::fs::read_to_string(dir.join("trajectories.csv")).unwrap();
    let mut rows = csv.lines();
    assert_eq!(rows.next(), Some("step,id,x,y,vx,vy"));
    let from_frames: Vec<String> = frames
        .iter()
        .flat_map(|(step, agents)| {
            agents.iter().map(move |(id, bits)| {
                let [x, y, vx, vy] = bits.map(f32::from_bits);
                format!("{step},{id},{x},{y},{vx},{vy}")
            })
        })
        .collect();
    assert_eq!(rows.map(str::to_owned).collect::<Vec<_>>(), from_frames);
    let json = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert_eq!(json, summary.to_json());
    // Nothing but the files: no temporary left behind.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 3);
}

#[test]
fn preferred_velocities_set_between_steps_are_the_ones_stepped() {
    let scene = toml(
        "[simulation]\ntime_step = 0.1\n[defaults]\nradius = 0.3\nmax_speed = 2.0\n\
         pref_speed = 1.0\n[[agents]]\nposition = [0.0, 0.0]\ngoal = [10.0, 0.0]\n",
    );
    let mut sim = Simulation::new(&scene).unwrap();
    assert_eq!(sim.step().unwrap(), None);
    let h = sim.world().handles().next().unwrap();
    // After a step the navigator has set the next step's preferred velocity: along +x.
    let pref = sim.world().pref_velocity(h).unwrap();
    assert!((pref - Vec2::X).length() < 1e-6, "{pref}");
    let before = sim.world().position(h).unwrap();
    sim.world_mut().set_pref_velocity(h, Vec2::Y).unwrap();
    sim.step().unwrap();
    let v = sim.world().velocity(h).unwrap();
    assert!(
        (v - Vec2::Y).length() < 1e-5,
        "the agent took {v}, not (0, 1)"
    );
    let moved = sim.world().position(h).unwrap() - before;
    assert!((moved - 0.1 * Vec2::Y).length() < 1e-5, "{moved}");
}

#[test]
fn the_number_of_threads_does_not_change_a_run() {
    // More than 1 024 agents, so that the world really steps in parallel.
    let scene = toml(
        "[simulation]\nseed = 3\n[defaults]\nradius = 0.4\n[[groups]]\nkind = \"grid\"\n\
         origin = [0, 0]\ncolumns = 40\nrows = 40\nspacing = 1.0\njitter = 0.05\n\
         mirror_goal = true\ncenter = [19.5, 19.5]\n",
    );
    let mut runs = Vec::new();
    for threads in [1, 2] {
        let options = RunOptions {
            steps: Some(8),
            threads: Some(threads),
            ..RunOptions::default()
        };
        let mut sim = Simulation::with_options(&scene, options).unwrap();
        let frames = Frames::default();
        sim.add_sink(Box::new(frames.clone()));
        let summary = sim.run().unwrap();
        assert_eq!(summary.threads, threads);
        runs.push(frames.take());
    }
    assert_eq!(runs[0].len(), 9);
    assert_eq!(runs[0], runs[1]);
}
