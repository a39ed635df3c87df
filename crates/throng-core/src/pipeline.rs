//! The step, stage by stage ([`step`] lists them): rebuild the neighbour index; for every
//! agent, in parallel, find its neighbours, solve for its new velocity (ORCA half-planes,
//! linear program) and keep it off the obstacles; integrate; then, in Throng mode, push
//! apart the agents that still overlap (the `separation` module).
//!
//! Each agent's new velocity depends only on the state before the step, and its neighbour
//! set is defined by a total order, so the result is the same on any number of threads.
//! What a stage hands the next is passed explicitly, in [`StepBuffers`].

use crate::agents::AgentColumns;
use crate::grid::{AgentNeighbor, EntryExtra, Grid, GridEntry, QueryScratch};
use crate::lp::{solve_velocity, Arithmetic};
use crate::math::{abs_sq, dot, Line};
use crate::obstacles::ObstacleSet;
use crate::orca::{agent_line, obstacle_lines, AgentState, OtherAgent};
use crate::pairs::{responsibility, separating_direction};
use crate::params::StepParams;
use crate::separation::{separate_overlaps, SeparationScratch};
use glam::Vec2;
use rayon::prelude::*;
use std::cell::RefCell;

/// Per-thread working memory of stage 2 (the per-agent velocity), kept between steps so
/// that the step allocates nothing once the buffers have grown.
#[derive(Default)]
pub struct Scratch {
    /// Agent neighbours of the current agent.
    pub agent_neighbors: Vec<AgentNeighbor>,
    /// Obstacle neighbours of the current agent: (distance², vertex index).
    pub obstacle_neighbors: Vec<(f32, u32)>,
    /// ORCA lines of the current agent.
    pub(crate) lines: Vec<Line>,
    /// Projected lines of the fallback linear program.
    pub(crate) projected: Vec<Line>,
    /// Contact lines of the current agent (Throng mode).
    pub(crate) contacts: Vec<Line>,
    /// Working memory of the neighbour query.
    pub(crate) query: QueryScratch,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// How far agents pressed together by a crowd may overlap before a contact line stops
/// them, as a fraction of their radius sum (see [`contact_lines`]).
pub const CONTACT_SLOP: f32 = 0.05;

/// A neighbour counts as coming towards an agent, for [`contact_lines`], when its velocity or
/// its preferred velocity points at the agent within 60° (the cosine of that angle): two
/// flows that meet head-on or obliquely then share the encounter through ORCA's reciprocal
/// lines, while agents merging at a door from the side still do not press into each other.
pub const ONCOMING_COS: f32 = 0.5;

/// Agents handled per parallel task: large enough to amortise scheduling, small enough to
/// balance two or more threads.
const CHUNK: usize = 256;

/// Stage 1: rebuilds the neighbour grid from the current positions.
pub fn rebuild_index(agents: &AgentColumns, grid: &mut Grid) {
    let summary = agents.summary();
    grid.rebuild(
        agents,
        summary.widest_range,
        cell_occupancy(summary.most_neighbors as usize),
        summary.uses_layers,
    );
}

/// Agents per grid cell for queries of `k` neighbours: a 3 × 3 block of cells then usually
/// holds the `k` nearest (at uniform density they lie within `sqrt(k / π)` spacings) with
/// a margin, and few candidates beyond them.
pub fn cell_occupancy(k: usize) -> f32 {
    (OCCUPANCY_MARGIN * k as f32 / std::f32::consts::PI).max(1.0)
}

const OCCUPANCY_MARGIN: f32 = 1.3;

/// Stage 2, per agent: finds the agent and obstacle neighbours of the agent at grid entry
/// `e` into `scratch`.
pub fn find_neighbors(
    agents: &AgentColumns,
    obstacles: &ObstacleSet,
    grid: &Grid,
    e: usize,
    scratch: &mut Scratch,
) {
    let i = grid.agent_of_entry()[e] as usize;
    let position = agents.position[i];
    let range =
        agents.params[i].time_horizon_obst * agents.params[i].max_speed + agents.params[i].radius;
    obstacles.neighbors(position, range * range, &mut scratch.obstacle_neighbors);
    let k = agents.params[i].max_neighbors as usize;
    let dist = agents.params[i].neighbor_dist;
    grid.k_nearest_with(
        e as u32,
        k,
        dist * dist,
        agents.params[i].avoid_mask,
        &mut scratch.agent_neighbors,
        &mut scratch.query,
    );
}

/// Stage 2, per agent: builds the ORCA lines of the agent at grid entry `e` from the
/// neighbours in `scratch` and solves for its new velocity, m/s (before
/// [`keep_off_obstacles`]).
pub fn solve_agent(
    agents: &AgentColumns,
    obstacles: &ObstacleSet,
    grid: &Grid,
    params: &StepParams,
    e: usize,
    scratch: &mut Scratch,
) -> Vec2 {
    let entries = grid.entries();
    let mine = &entries[e];
    let i = grid.agent_of_entry()[e] as usize;
    let me = AgentState {
        position: mine.position,
        velocity: mine.velocity,
        radius: mine.radius,
        order: mine.order,
    };
    scratch.lines.clear();
    obstacle_lines(
        &me,
        1.0 / agents.params[i].time_horizon_obst,
        obstacles.vertices(),
        &scratch.obstacle_neighbors,
        &mut scratch.lines,
    );
    let num_obst_lines = scratch.lines.len();
    let inv_time_horizon = 1.0 / agents.params[i].time_horizon;
    let inv_time_step = 1.0 / params.time_step;
    let extra = grid.extra();
    let my_priority = agents.params[i].priority;
    for n in &scratch.agent_neighbors {
        let o = &entries[n.entry as usize];
        let other = OtherAgent {
            position: o.position,
            velocity: o.velocity,
            radius: o.radius,
            order: o.order,
        };
        let share = share_of(
            agents.params[i].layer,
            my_priority,
            &extra[n.entry as usize],
            params,
        );
        scratch.lines.push(agent_line(
            &me,
            &other,
            inv_time_horizon,
            inv_time_step,
            share,
        ));
    }
    let mut pref = agents.pref_velocity[i];
    if !params.rvo2_compatible && params.right_bias > 0.0 {
        if let Some(e) = leans_right(
            &scratch.lines[..num_obst_lines],
            &scratch.lines[num_obst_lines..],
            pref,
            mine,
            &scratch.agent_neighbors,
            grid,
            &agents.pref_velocity,
        ) {
            // Blocked by an oncoming agent: lean to the right. Two agents in a perfectly
            // symmetric encounter then both keep right and pass instead of stopping face to
            // face. An agent that takes less of the avoidance (a higher priority) leans less:
            // fully at an equal share, not more when it takes more.
            let share = share_of(
                agents.params[i].layer,
                my_priority,
                &extra[e as usize],
                params,
            );
            let lean = params.right_bias * (2.0 * share).min(1.0);
            pref += lean * Vec2::new(pref.y, -pref.x);
        }
    }
    let arithmetic = if params.rvo2_compatible {
        Arithmetic::Rvo2
    } else {
        Arithmetic::Robust
    };
    let max_speed = agents.params[i].max_speed;
    let mut velocity = solve_velocity(
        &scratch.lines,
        num_obst_lines,
        max_speed,
        pref,
        &mut scratch.projected,
        arithmetic,
    );
    // The contact lines are hard: if the velocity breaks one, solve again with them after
    // the obstacle lines. (If it breaks none, adding them changes nothing: the solution
    // already lies in the smaller region.)
    if !params.rvo2_compatible
        && breaks_contact(
            mine,
            max_speed,
            params.time_step,
            &scratch.agent_neighbors,
            entries,
            velocity,
        )
    {
        scratch.contacts.clear();
        contact_lines(
            mine,
            max_speed,
            params.time_step,
            &scratch.agent_neighbors,
            grid,
            &agents.pref_velocity,
            &mut scratch.contacts,
        );
        if !scratch.contacts.is_empty() {
            let lines = &mut scratch.lines;
            lines.splice(
                num_obst_lines..num_obst_lines,
                scratch.contacts.iter().copied(),
            );
            velocity = solve_velocity(
                lines,
                num_obst_lines + scratch.contacts.len(),
                max_speed,
                pref,
                &mut scratch.projected,
                arithmetic,
            );
        }
    }
    velocity
}

/// Throng mode: appends a hard line for every neighbour that the agent touches or could touch
/// within the step and that is not coming towards it (one it follows, or one standing or
/// crossing), so that it never closes more than half the gap to it: the agent's velocity
/// towards the neighbour (along the line of centres) stays at most
/// `max(gap, 0) / (2 · time_step)`, the gap measured to an overlap of [`CONTACT_SLOP`] of the
/// radius sum. Zero velocity meets every such line, so together with the obstacle lines
/// (which a static obstacle's zero velocity also meets) they are always feasible and the
/// linear program keeps them hard.
///
/// ORCA's agent lines are soft in a jam: when they admit no common velocity, linear program 3
/// spreads the violation over them, and agents pressed from behind advance into those in
/// front. At a door or in a jam the crowd then compresses past close packing (27 % of the
/// radius sum at the evacuation scene's door) and no separation can undo that within a
/// step. A contact line forbids exactly that advance while leaving every sideways motion
/// free. The slop lets agents that are pressed together still slide past one another; with
/// none, packed crowds lock solid.
fn contact_lines(
    me: &GridEntry,
    max_speed: f32,
    time_step: f32,
    neighbors: &[AgentNeighbor],
    grid: &Grid,
    pref_velocity: &[Vec2],
    lines: &mut Vec<Line>,
) {
    for_each_contact(
        me,
        max_speed,
        time_step,
        neighbors,
        grid.entries(),
        |n, line| {
            let wants = pref_velocity[grid.agent_of_entry()[n.entry as usize] as usize];
            if !coming(wants, line) {
                lines.push(line);
            }
            false
        },
    );
}

/// Whether `velocity` breaks a contact line of a neighbour that is not coming towards the
/// agent by its velocity (the cheap first test; [`contact_lines`] also asks about the
/// neighbour's preferred velocity).
fn breaks_contact(
    me: &GridEntry,
    max_speed: f32,
    time_step: f32,
    neighbors: &[AgentNeighbor],
    entries: &[GridEntry],
    velocity: Vec2,
) -> bool {
    // The contact test v·n ≤ gap⁺ / (2 dt), first without normalising n (most neighbours
    // pass it), then in full.
    let reach = 2.0 * max_speed * time_step;
    for n in neighbors {
        let other = &entries[n.entry as usize];
        let contact = (me.radius + other.radius) * (1.0 - CONTACT_SLOP);
        let dist_sq = n.dist_sq();
        if dist_sq >= (contact + reach) * (contact + reach) {
            break;
        }
        let towards = other.position - me.position;
        let closing = dot(velocity, towards);
        if closing <= 0.0 && dist_sq > 0.0 {
            // Moving away or across: nothing to break.
            continue;
        }
        let dist = dist_sq.sqrt();
        let allowed = (dist - contact).max(0.0) / (2.0 * time_step);
        if dist > 0.0 && closing <= allowed * dist {
            continue;
        }
        let normal = -separating_direction(towards, me.order, other.order);
        let line = Line {
            point: normal * allowed,
            direction: Vec2::new(-normal.y, normal.x),
        };
        if !coming(other.velocity, line) && line.violation(velocity) > 0.0 {
            return true;
        }
    }
    false
}

/// Calls `f(neighbour, line)` with the contact line of each neighbour close enough for one
/// to bind and not coming towards the agent by its velocity, nearest first, until `f`
/// returns true; returns whether it did.
#[inline(always)]
fn for_each_contact(
    me: &GridEntry,
    max_speed: f32,
    time_step: f32,
    neighbors: &[AgentNeighbor],
    entries: &[GridEntry],
    mut f: impl FnMut(&AgentNeighbor, Line) -> bool,
) -> bool {
    // Only a gap under what both can close in a step can bind.
    let reach = 2.0 * max_speed * time_step;
    for n in neighbors {
        let other = &entries[n.entry as usize];
        let contact = (me.radius + other.radius) * (1.0 - CONTACT_SLOP);
        let dist_sq = n.dist_sq();
        if dist_sq >= (contact + reach) * (contact + reach) {
            // Neighbours come nearest first: nobody further on binds either.
            break;
        }
        let gap = dist_sq.sqrt() - contact;
        let towards = other.position - me.position;
        // Unit vector towards the other (coincident agents: opposite to the way they part).
        let normal = -separating_direction(towards, me.order, other.order);
        let line = Line {
            point: normal * (gap.max(0.0) / (2.0 * time_step)),
            direction: Vec2::new(-normal.y, normal.x),
        };
        // A neighbour that comes, or wants to come, towards this agent (see
        // [`ONCOMING_COS`]) has no contact line: ORCA's reciprocal lines share that
        // encounter, and agents of two opposing flows must still be able to squeeze past
        // each other (with a contact line they lock solid face to face).
        if !coming(other.velocity, line) && f(n, line) {
            return true;
        }
    }
    false
}

/// Whether `v` points at the agent whose contact `line` is (its normal is the line's
/// direction turned right) within the angle of [`ONCOMING_COS`].
#[inline(always)]
fn coming(v: Vec2, line: Line) -> bool {
    let normal = Vec2::new(line.direction.y, -line.direction.x);
    dot(v, normal) < -ONCOMING_COS * abs_sq(v).sqrt()
}

/// Whether the right-hand bias applies: the preferred velocity `pref` is blocked by the line
/// of an agent that approaches this one: their distance shrinks, or, standing face to face
/// in a jam, each wants to go towards the other (the encounter the bias exists for); and by
/// no obstacle line. Against a wall the bias would turn the slide along the face that the
/// obstacle line imposes, and where the goal's slope equals the bias it cancels the slide
/// exactly and pins the agent to the wall; a neighbour that is not being approached needs no
/// tie broken.
fn leans_right(
    obstacle_lines: &[Line],
    agent_lines: &[Line],
    pref: Vec2,
    me: &GridEntry,
    neighbors: &[AgentNeighbor],
    grid: &Grid,
    pref_velocity: &[Vec2],
) -> Option<u32> {
    let entries = grid.entries();
    if obstacle_lines.iter().any(|l| l.violation(pref) > 0.0) {
        return None;
    }
    let (_, n) = agent_lines.iter().zip(neighbors).find(|(line, n)| {
        if line.violation(pref) <= 0.0 {
            return false;
        }
        let other = &entries[n.entry as usize];
        let towards = other.position - me.position;
        let closing = dot(other.velocity - me.velocity, towards) < 0.0;
        // Face to face in a jam nobody moves, yet both want to pass.
        let wants = pref_velocity[grid.agent_of_entry()[n.entry as usize] as usize];
        closing || (dot(pref, towards) > 0.0 && dot(wants, towards) < 0.0)
    })?;
    Some(n.entry)
}

/// The share of the avoidance an agent in layers `layer` with priority `mine` takes on
/// against the agent described by `theirs`: all of it if the other does not avoid it (a
/// locked agent avoids nobody), one half in RVO2-compatible mode, else by priority
/// ([`responsibility`]).
#[inline(always)]
fn share_of(layer: u32, mine: f32, theirs: &EntryExtra, params: &StepParams) -> f32 {
    if theirs.avoid_mask & layer == 0 {
        // The other does not avoid this agent: all the avoidance is ours.
        1.0
    } else if params.rvo2_compatible {
        0.5
    } else {
        responsibility(mine, theirs.priority)
    }
}

/// Corrects a velocity that would end the step nearer to an obstacle edge than
/// the agent's radius (or, if it already is nearer, nearer than now).
///
/// Each nearby edge (the agent is on its outer side) pushes the end point back out: along
/// the edge's outward normal by the signed distance where the end point lies beside the
/// edge (so an end point that crossed it comes back), or away from the vertex beyond the
/// edge's ends. Two passes let corners settle. A correction that would end inside an
/// obstacle the agent is not in is dropped, so the result is never worse than ORCA's.
fn corrected_off_obstacles(
    me: &AgentState,
    velocity: Vec2,
    time_step: f32,
    obstacles: &ObstacleSet,
    near: &[(f32, u32)],
) -> Vec2 {
    let vertices = obstacles.vertices();
    let mut end = me.position + velocity * time_step;
    let mut corrected = false;
    for _ in 0..2 {
        for &(dist_sq_now, v) in near {
            let edge = &vertices[v as usize];
            let (a, b) = (edge.point, vertices[edge.next as usize].point);
            let allowed = me.radius.min(dist_sq_now.sqrt());
            let ab = b - a;
            let outward = Vec2::new(edge.unit_dir.y, -edge.unit_dir.x);
            let t = dot(end - a, ab) / abs_sq(ab);
            if (0.0..=1.0).contains(&t) {
                let side = dot(end - a, outward);
                if side < allowed {
                    end += outward * (allowed - side);
                    corrected = true;
                }
            } else {
                // Beyond an end of the edge: only the vertex there is near, and only on the
                // outer side (behind the line is the neighbouring edge's business).
                let vertex = if t < 0.0 { a } else { b };
                let away = end - vertex;
                let dist_sq = abs_sq(away);
                if dot(away, outward) >= 0.0 && dist_sq < allowed * allowed && dist_sq > 0.0 {
                    end = vertex + away * (allowed / dist_sq.sqrt());
                    corrected = true;
                }
            }
        }
    }
    if !corrected || (obstacles.contains_point(end) && !obstacles.contains_point(me.position)) {
        velocity
    } else {
        (end - me.position) * (1.0 / time_step)
    }
}

/// Stage 2, per agent (Throng mode): `velocity` (m/s, from [`solve_agent`]) corrected so
/// that the agent at grid entry `e` does not end the step nearer to an obstacle edge than
/// its radius (or, if it already is nearer, nearer than now); reads the obstacle neighbours
/// in `scratch`. Returns `velocity` unchanged in
/// RVO2-compatible mode or without obstacles near.
///
/// ORCA's obstacle half-planes hold to first order only: an agent rounding a corner
/// tangentially can cut into it by millimetres, and RVO2 never pushes it back out.
#[inline(always)]
pub fn keep_off_obstacles(
    obstacles: &ObstacleSet,
    grid: &Grid,
    params: &StepParams,
    e: usize,
    velocity: Vec2,
    scratch: &Scratch,
) -> Vec2 {
    if params.rvo2_compatible || scratch.obstacle_neighbors.is_empty() {
        return velocity;
    }
    let mine = &grid.entries()[e];
    let me = AgentState {
        position: mine.position,
        velocity: mine.velocity,
        radius: mine.radius,
        order: mine.order,
    };
    corrected_off_obstacles(
        &me,
        velocity,
        params.time_step,
        obstacles,
        &scratch.obstacle_neighbors,
    )
}

/// Stage 2, per agent: a squared distance (m²) within which the neighbour query of the
/// agent at grid entry `e` saw no other agent: its nearest neighbour's, or the whole range
/// when it found none; 0 when that says nothing (layers in use, or no neighbours asked
/// for). The separation stage skips agents this far from everyone.
#[inline(always)]
pub fn clearance(agents: &AgentColumns, grid: &Grid, e: usize, scratch: &Scratch) -> f32 {
    let i = grid.agent_of_entry()[e] as usize;
    let p = &agents.params[i];
    if !grid.uses_layers() && p.max_neighbors > 0 {
        scratch.agent_neighbors.first().map_or_else(
            || p.neighbor_dist * p.neighbor_dist,
            |nearest| nearest.dist_sq(),
        )
    } else {
        0.0
    }
}

/// Runs `agent(e, scratch)` for every grid entry `e`, in parallel above
/// [`StepParams::serial_below`] agents, each thread with its own [`Scratch`]; the new
/// velocity it returns goes to `velocity[e]` and the clearance to `clearance[e]`. The
/// buffers only change length: every element is written.
fn for_each_agent(
    agents: &AgentColumns,
    params: &StepParams,
    velocity: &mut Vec<Vec2>,
    clearance: &mut Vec<f32>,
    agent: impl Fn(usize, &mut Scratch) -> (Vec2, f32) + Sync,
) {
    let n = agents.len();
    velocity.resize(n, Vec2::ZERO);
    clearance.resize(n, 0.0);
    let chunk = |c: usize, (slice, clear): (&mut [Vec2], &mut [f32])| {
        SCRATCH.with(|s| {
            let scratch = &mut s.borrow_mut();
            for (k, (v, clear)) in slice.iter_mut().zip(clear).enumerate() {
                (*v, *clear) = agent(c * CHUNK + k, scratch);
            }
        })
    };
    if n < params.serial_below {
        velocity
            .chunks_mut(CHUNK)
            .zip(clearance.chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, s)| chunk(c, s));
    } else {
        velocity
            .par_chunks_mut(CHUNK)
            .zip(clearance.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, s)| chunk(c, s));
    }
}

/// Stage 3: takes the new velocities (in grid-entry order) and moves every agent,
/// `p += v * dt`; in parallel above [`StepParams::serial_below`] agents.
pub fn integrate(
    agents: &mut AgentColumns,
    grid: &mut Grid,
    new_velocity: &[Vec2],
    params: &StepParams,
) {
    let time_step = params.time_step;
    let entry_of_agent = grid.entry_of_agent();
    let serial = agents.len() < params.serial_below;
    let chunk = |(c, (velocity, position)): (usize, (&mut [Vec2], &mut [Vec2]))| {
        let entries = &entry_of_agent[c * CHUNK..];
        for ((v, p), &e) in velocity.iter_mut().zip(position.iter_mut()).zip(entries) {
            let nv = new_velocity[e as usize];
            *v = nv;
            *p += nv * time_step;
        }
    };
    let (velocity, position) = (&mut agents.velocity, &mut agents.position);
    if serial {
        velocity
            .chunks_mut(CHUNK)
            .zip(position.chunks_mut(CHUNK))
            .enumerate()
            .for_each(chunk);
    } else {
        velocity
            .par_chunks_mut(CHUNK)
            .zip(position.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(chunk);
    }
    // The grid's entries move too, so that the separation stage can query it at the new
    // positions without a rebuild.
    grid.advance(new_velocity, time_step, serial);
}

/// The velocities the game set for kinematic agents (not paused), in `out`, to give them
/// back after the integration (which moves them by none). Only when some agent is
/// kinematic.
#[cold]
#[inline(never)]
fn kinematic_velocities(agents: &AgentColumns, out: &mut Vec<(u32, Vec2)>) {
    out.clear();
    for (i, p) in agents.params.iter().enumerate() {
        if p.kinematic && !p.paused {
            out.push((i as u32, agents.velocity[i]));
        }
    }
}

/// Working memory of a step kept between steps, so that the step allocates nothing once it
/// has grown: what one stage hands the next, and the separation stage's own.
#[derive(Clone, Debug, Default)]
pub struct StepBuffers {
    /// The new velocity of every agent, m/s, in grid-entry order (stage 2 to stage 3).
    new_velocity: Vec<Vec2>,
    /// Per grid entry, a squared distance (m²) within which stage 2's query saw nobody
    /// (see [`clearance`]; stage 2 to stage 4).
    clearance: Vec<f32>,
    /// The overlap separation's working memory.
    separation: SeparationScratch,
    /// Kinematic agents' velocities, kept across the integration (column, m/s).
    kinematic: Vec<(u32, Vec2)>,
}

/// The new velocity of an agent whose velocity is not solved (rare, kept out of the
/// per-agent loop's way): a locked agent's preferred one, up to its max speed; none for a
/// paused or kinematic one, which the step does not move (a kinematic agent's velocity is
/// given back after the integration, from [`kinematic_velocities`]).
#[cold]
#[inline(never)]
fn fixed_velocity(agents: &AgentColumns, i: usize) -> Vec2 {
    let p = &agents.params[i];
    if p.paused | p.kinematic {
        return Vec2::ZERO;
    }
    agents.pref_velocity[i].clamp_length_max(p.max_speed)
}

/// One whole step, the stages in order.
pub fn step(
    agents: &mut AgentColumns,
    obstacles: &ObstacleSet,
    grid: &mut Grid,
    params: &StepParams,
    buffers: &mut StepBuffers,
) {
    // 0. Summary: reads the agents' parameters; writes what the stages need of all of them
    //    at once (only after a change).
    agents.refresh_summary();
    // 1. Index: reads positions, velocities and parameters; writes the grid (entries in
    //    cell order).
    rebuild_index(agents, grid);
    // 2. Per agent, in parallel, in grid-entry order; reads the grid, the obstacles and the
    //    preferred velocities; writes `new_velocity` and `clearance`.
    let new_velocity = &mut buffers.new_velocity;
    for_each_agent(
        agents,
        params,
        new_velocity,
        &mut buffers.clearance,
        |e, scratch| {
            // 2a. Neighbours: reads the grid and the obstacles; writes the agent and obstacle
            //     neighbour lists in `scratch`.
            find_neighbors(agents, obstacles, grid, e, scratch);
            // 2b. Clearance: reads the agent neighbour list; writes how far nobody is.
            let clear = clearance(agents, grid, e, scratch);
            // 2c. Velocity: reads the neighbour lists, the entries and the preferred velocity;
            //     writes the ORCA velocity (half-planes, contact lines, linear program). A
            //     locked agent takes its preferred velocity as it is (up to its max speed);
            //     a paused or kinematic one does not move.
            let i = grid.agent_of_entry()[e] as usize;
            if agents.params[i].fixed() {
                return (fixed_velocity(agents, i), clear);
            }
            let velocity = solve_agent(agents, obstacles, grid, params, e, scratch);
            // 2d. Keep off obstacles (Throng mode): reads that velocity and the obstacle
            //     neighbours; writes the corrected velocity.
            let velocity = keep_off_obstacles(obstacles, grid, params, e, velocity, scratch);
            (velocity, clear)
        },
    );
    // 3. Integration: reads `new_velocity`; writes velocities and positions (the columns
    //    and the grid's entries).
    let kinematic = agents.summary().any_kinematic;
    if kinematic {
        kinematic_velocities(agents, &mut buffers.kinematic);
    }
    integrate(agents, grid, new_velocity, params);
    if kinematic {
        for &(i, v) in &buffers.kinematic {
            agents.velocity[i as usize] = v;
        }
    }
    // 4. Separation (Throng mode): reads positions, the grid and `clearance`; writes
    //    positions (the columns and the grid's entries).
    if !params.rvo2_compatible {
        separate_overlaps(
            agents,
            obstacles,
            grid,
            params,
            &buffers.clearance,
            &mut buffers.separation,
        );
    }
}
