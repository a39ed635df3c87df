//! The step, stage by stage: rebuild the neighbour index, compute every agent's new velocity
//! (neighbour queries, ORCA half-planes, linear program), then integrate.
//!
//! Each agent's new velocity depends only on the state before the step, and its neighbour
//! set is defined by a total order, so the result is the same on any number of threads.

use crate::agents::AgentColumns;
use crate::grid::{AgentNeighbor, Grid};
use crate::lp::solve_velocity;
use crate::math::Line;
use crate::obstacles::ObstacleSet;
use crate::orca::{agent_line, obstacle_lines, AgentState, OtherAgent};
use crate::params::StepParams;
use glam::Vec2;
use rayon::prelude::*;
use std::cell::RefCell;

/// Per-thread working memory of the velocity stage, kept between steps so that the step
/// allocates nothing once the buffers have grown.
#[derive(Default)]
pub struct Scratch {
    /// Agent neighbours of the current agent.
    pub agent_neighbors: Vec<AgentNeighbor>,
    /// Obstacle neighbours of the current agent: (distance², vertex index).
    pub obstacle_neighbors: Vec<(f32, u32)>,
    /// ORCA lines of the current agent.
    pub lines: Vec<Line>,
    /// Projected lines of the fallback linear program.
    pub projected: Vec<Line>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// Agents handled per parallel task: large enough to amortise scheduling, small enough to
/// balance two or more threads.
const CHUNK: usize = 256;

/// Stage 1: rebuilds the neighbour grid from the current positions.
pub fn rebuild_index(agents: &AgentColumns, grid: &mut Grid) {
    grid.rebuild(&agents.position);
}

/// Finds the agent and obstacle neighbours of agent `i` into `scratch`.
pub fn find_neighbors(
    agents: &AgentColumns,
    obstacles: &ObstacleSet,
    grid: &Grid,
    i: usize,
    scratch: &mut Scratch,
) {
    let position = agents.position[i];
    let range = agents.time_horizon_obst[i] * agents.max_speed[i] + agents.radius[i];
    obstacles.neighbors(position, range * range, &mut scratch.obstacle_neighbors);
    let k = agents.max_neighbors[i] as usize;
    let dist = agents.neighbor_dist[i];
    grid.k_nearest(
        position,
        i as u32,
        k,
        dist * dist,
        &agents.seq,
        &mut scratch.agent_neighbors,
    );
}

/// Builds the ORCA lines of agent `i` from the neighbours in `scratch` and solves for its
/// new velocity.
pub fn solve_agent(
    agents: &AgentColumns,
    obstacles: &ObstacleSet,
    params: &StepParams,
    i: usize,
    scratch: &mut Scratch,
) -> Vec2 {
    let me = AgentState {
        position: agents.position[i],
        velocity: agents.velocity[i],
        radius: agents.radius[i],
    };
    scratch.lines.clear();
    obstacle_lines(
        &me,
        1.0 / agents.time_horizon_obst[i],
        obstacles.vertices(),
        &scratch.obstacle_neighbors,
        &mut scratch.lines,
    );
    let num_obst_lines = scratch.lines.len();
    let inv_time_horizon = 1.0 / agents.time_horizon[i];
    let inv_time_step = 1.0 / params.time_step;
    for n in &scratch.agent_neighbors {
        let j = n.index as usize;
        let other = OtherAgent {
            position: agents.position[j],
            velocity: agents.velocity[j],
            radius: agents.radius[j],
        };
        scratch.lines.push(agent_line(
            &me,
            &other,
            inv_time_horizon,
            inv_time_step,
            0.5,
        ));
    }
    solve_velocity(
        &scratch.lines,
        num_obst_lines,
        agents.max_speed[i],
        agents.pref_velocity[i],
        &mut scratch.projected,
    )
}

fn new_velocity(
    agents: &AgentColumns,
    obstacles: &ObstacleSet,
    grid: &Grid,
    params: &StepParams,
    i: usize,
    scratch: &mut Scratch,
) -> Vec2 {
    find_neighbors(agents, obstacles, grid, i, scratch);
    solve_agent(agents, obstacles, params, i, scratch)
}

/// Stage 2: every agent's new velocity into `out`, in parallel above
/// [`StepParams::serial_below`] agents.
pub fn compute_velocities(
    agents: &AgentColumns,
    obstacles: &ObstacleSet,
    grid: &Grid,
    params: &StepParams,
    out: &mut Vec<Vec2>,
) {
    let n = agents.len();
    out.clear();
    out.resize(n, Vec2::ZERO);
    let chunk = |c: usize, slice: &mut [Vec2]| {
        SCRATCH.with(|s| {
            let scratch = &mut s.borrow_mut();
            for (k, v) in slice.iter_mut().enumerate() {
                *v = new_velocity(agents, obstacles, grid, params, c * CHUNK + k, scratch);
            }
        })
    };
    if n < params.serial_below {
        out.chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, s)| chunk(c, s));
    } else {
        out.par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, s)| chunk(c, s));
    }
}

/// Stage 3: takes the new velocities and moves every agent, `p += v * dt`.
pub fn integrate(agents: &mut AgentColumns, new_velocity: &[Vec2], time_step: f32) {
    for ((v, p), nv) in agents
        .velocity
        .iter_mut()
        .zip(agents.position.iter_mut())
        .zip(new_velocity)
    {
        *v = *nv;
        *p += *nv * time_step;
    }
}

/// One whole step: the three stages in order.
pub fn step(
    agents: &mut AgentColumns,
    obstacles: &ObstacleSet,
    grid: &mut Grid,
    params: &StepParams,
    new_velocity: &mut Vec<Vec2>,
) {
    rebuild_index(agents, grid);
    compute_velocities(agents, obstacles, grid, params, new_velocity);
    integrate(agents, new_velocity, params.time_step);
}
