//! Small situations with a known right answer: pairs of agents and an agent near walls.

use throng_core::glam::Vec2;
use throng_core::{abs_sq, normalize};
use throng_core::{AgentHandle, AgentParams, ObstacleKind, StepParams, World};

fn world(time_step: f32) -> World {
    World::new(StepParams {
        time_step,
        ..StepParams::default()
    })
    .unwrap()
}

fn steer(world: &mut World, agent: AgentHandle, goal: Vec2) {
    let g = goal - world.position(agent).unwrap();
    let v = if abs_sq(g) > 1.0 { normalize(g) } else { g };
    world.set_pref_velocity(agent, v).unwrap();
}

/// Runs until both agents are near their goals; returns the smallest gap (centre distance
/// minus the radius sum) seen on the way.
fn run_pair(world: &mut World, agents: [(AgentHandle, Vec2); 2], steps: usize) -> f32 {
    let mut min_gap = f32::INFINITY;
    let radius_sum = world.agent_params(agents[0].0).unwrap().radius
        + world.agent_params(agents[1].0).unwrap().radius;
    for _ in 0..steps {
        for (h, g) in agents {
            steer(world, h, g);
        }
        world.step();
        let d = world
            .position(agents[0].0)
            .unwrap()
            .distance(world.position(agents[1].0).unwrap());
        min_gap = min_gap.min(d - radius_sum);
    }
    min_gap
}

#[test]
fn two_agents_head_on_pass_without_touching() {
    let mut w = world(0.25);
    // A tiny offset: ORCA (like RVO2) has no preference between left and right, and an
    // exactly symmetric pair is the subject of the robustness tests.
    let a = w.add_agent(Vec2::new(-20.0, 0.0)).unwrap();
    let b = w.add_agent(Vec2::new(20.0, 0.01)).unwrap();
    let ga = Vec2::new(20.0, 0.0);
    let gb = Vec2::new(-20.0, 0.0);
    let gap = run_pair(&mut w, [(a, ga), (b, gb)], 400);
    assert!(gap > -1e-3, "agents overlapped by {}", -gap);
    assert!(w.position(a).unwrap().distance(ga) < 1.5);
    assert!(w.position(b).unwrap().distance(gb) < 1.5);
    // They passed each other sideways, in opposite directions (reciprocity).
}

#[test]
fn two_agents_at_right_angles_cross_without_touching() {
    let mut w = world(0.25);
    let a = w.add_agent(Vec2::new(-20.0, 0.0)).unwrap();
    // B starts 3 m farther out: an exactly mirror-symmetric crossing is a deadlock for
    // plain ORCA (and RVO2), the subject of the robustness tests.
    let b = w.add_agent(Vec2::new(0.0, -23.0)).unwrap();
    let ga = Vec2::new(20.0, 0.0);
    let gb = Vec2::new(0.0, 20.0);
    let gap = run_pair(&mut w, [(a, ga), (b, gb)], 400);
    assert!(gap > -1e-3, "agents overlapped by {}", -gap);
    assert!(w.position(a).unwrap().distance(ga) < 1.5);
    assert!(w.position(b).unwrap().distance(gb) < 1.5);
}

#[test]
fn head_on_agents_share_the_avoidance() {
    // Both deviate: neither walks a straight line while the other dodges.
    let mut w = world(0.25);
    let a = w.add_agent(Vec2::new(-10.0, 0.0)).unwrap();
    let b = w.add_agent(Vec2::new(10.0, 0.05)).unwrap();
    let (mut max_a, mut max_b) = (0.0f32, 0.0f32);
    for _ in 0..80 {
        steer(&mut w, a, Vec2::new(10.0, 0.0));
        steer(&mut w, b, Vec2::new(-10.0, 0.05));
        w.step();
        max_a = max_a.max(w.position(a).unwrap().y.abs());
        max_b = max_b.max((w.position(b).unwrap().y - 0.05).abs());
    }
    assert!(max_a > 0.5 && max_b > 0.5, "deviations {max_a} and {max_b}");
    assert!((max_a - max_b).abs() < 0.25 * max_a.max(max_b));
}

fn wall_world() -> World {
    let mut w = world(0.1);
    w.set_agent_defaults(AgentParams {
        radius: 0.5,
        max_speed: 2.0,
        neighbor_dist: 5.0,
        max_neighbors: 10,
        time_horizon: 2.0,
        time_horizon_obst: 2.0,
        ..Default::default()
    })
    .unwrap();
    w
}

/// Steps an agent towards `goal`; returns the largest penetration into any obstacle
/// (radius minus distance to the nearest edge, or the whole radius plus depth when the
/// centre is inside) and the final position.
fn run_near_obstacles(w: &mut World, agent: AgentHandle, goal: Vec2, steps: usize) -> (f32, Vec2) {
    let radius = w.agent_params(agent).unwrap().radius;
    let mut worst = f32::NEG_INFINITY;
    for _ in 0..steps {
        steer(w, agent, goal);
        w.step();
        let p = w.position(agent).unwrap();
        let d = w.obstacles().distance_to_edges(p);
        let pen = if w.obstacles().contains_point(p) {
            radius + d
        } else {
            radius - d
        };
        worst = worst.max(pen);
    }
    (worst, w.position(agent).unwrap())
}

#[test]
fn agent_slides_along_a_wall_it_walks_into_obliquely() {
    let mut w = wall_world();
    // A long solid wall along y in [0, 1], the agent below it heading up and to the right.
    w.add_obstacle(
        &[
            Vec2::new(-50.0, 0.0),
            Vec2::new(50.0, 0.0),
            Vec2::new(50.0, 1.0),
            Vec2::new(-50.0, 1.0),
        ],
        ObstacleKind::Solid,
    )
    .unwrap();
    let a = w.add_agent(Vec2::new(0.0, -3.0)).unwrap();
    let goal = Vec2::new(30.0, 10.0);
    let (worst, end) = run_near_obstacles(&mut w, a, goal, 300);
    assert!(worst < 1e-3, "entered the wall by {worst}");
    // It kept moving right along the wall instead of stopping at it.
    assert!(end.x > 20.0, "ended at {end}");
    assert!(end.y < 0.0 && end.y > -1.0, "not against the wall: {end}");
}

#[test]
fn agent_walks_around_a_convex_corner() {
    let mut w = wall_world();
    // A square block; the agent must round its lower-right corner to reach the goal behind.
    w.add_obstacle(
        &[
            Vec2::new(-5.0, 0.0),
            Vec2::new(5.0, 0.0),
            Vec2::new(5.0, 10.0),
            Vec2::new(-5.0, 10.0),
        ],
        ObstacleKind::Solid,
    )
    .unwrap();
    let a = w.add_agent(Vec2::new(4.0, -3.0)).unwrap();
    // The goal is straight above, past the block's right side.
    let goal = Vec2::new(6.0, 14.0);
    let (worst, end) = run_near_obstacles(&mut w, a, goal, 400);
    assert!(worst < 1e-3, "entered the block by {worst}");
    assert!(end.distance(goal) < 0.5, "ended at {end}");
}

#[test]
fn agent_stays_out_of_a_non_convex_corner() {
    let mut w = wall_world();
    // An L-shaped block (counter-clockwise); its inner corner at (2, 2) is non-convex. The
    // agent heads for a goal beyond the inner corner, so it is pushed into the notch
    // between the two arms and must stay out of both.
    let l = [
        Vec2::new(0.0, 0.0),
        Vec2::new(10.0, 0.0),
        Vec2::new(10.0, 2.0),
        Vec2::new(2.0, 2.0),
        Vec2::new(2.0, 10.0),
        Vec2::new(0.0, 10.0),
    ];
    w.add_obstacle(&l, ObstacleKind::Solid).unwrap();
    assert!(!w.obstacles().vertices()[3].is_convex);
    let a = w.add_agent(Vec2::new(8.0, 8.0)).unwrap();
    let goal = Vec2::new(-5.0, -5.0);
    let (worst, end) = run_near_obstacles(&mut w, a, goal, 300);
    assert!(worst < 1e-3, "entered the obstacle by {worst}");
    // Trapped in the notch, against the corner: close to (2.5, 2.5), never inside.
    assert!(end.distance(Vec2::new(2.5, 2.5)) < 0.5, "ended at {end}");
}

#[test]
fn agent_inside_a_boundary_stays_inside() {
    let mut w = wall_world();
    // A room, clockwise: agents stay inside. The goal lies outside the room.
    w.add_obstacle(
        &[
            Vec2::new(-5.0, -5.0),
            Vec2::new(-5.0, 5.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(5.0, -5.0),
        ],
        ObstacleKind::Boundary,
    )
    .unwrap();
    let a = w.add_agent(Vec2::ZERO).unwrap();
    let (worst, end) = run_near_obstacles(&mut w, a, Vec2::new(20.0, 3.0), 200);
    assert!(worst < 1e-3, "left the room by {worst}");
    assert!(end.x > 4.0 && end.x < 4.5, "not against the wall: {end}");
}

/// Largest lateral excursion of each agent of a nearly head-on pair, with priorities.
fn deviations(priority_a: f32, priority_b: f32) -> (f32, f32) {
    let mut w = world(0.25);
    let a = w.add_agent(Vec2::new(-10.0, 0.0)).unwrap();
    let b = w.add_agent(Vec2::new(10.0, 0.05)).unwrap();
    w.set_priority(a, priority_a).unwrap();
    w.set_priority(b, priority_b).unwrap();
    let (mut da, mut db) = (0.0f32, 0.0f32);
    for _ in 0..80 {
        steer(&mut w, a, Vec2::new(10.0, 0.0));
        steer(&mut w, b, Vec2::new(-10.0, 0.05));
        w.step();
        da = da.max(w.position(a).unwrap().y.abs());
        db = db.max((w.position(b).unwrap().y - 0.05).abs());
    }
    (da, db)
}

#[test]
fn a_priority_agent_yields_less() {
    let (even_a, even_b) = deviations(1.0, 1.0);
    let (vip, other) = deviations(4.0, 1.0);
    assert!(
        vip < 0.6 * even_a,
        "priority agent deviated {vip} (equal: {even_a})"
    );
    assert!(
        other > even_b,
        "the other deviated {other} (equal: {even_b})"
    );
    assert!(world(0.25)
        .set_priority(AgentHandle::invalid(), 1.0)
        .is_err());
}

#[test]
fn agents_outside_the_avoid_mask_are_ignored() {
    let run = |mask_a: u32| {
        let mut w = world(0.25);
        let a = w.add_agent(Vec2::new(-10.0, 0.0)).unwrap();
        let b = w.add_agent(Vec2::new(10.0, 0.05)).unwrap();
        // B is a "ghost" in layer 2; A avoids only what `mask_a` names, B avoids nobody.
        w.set_layers(b, 2, 0).unwrap();
        w.set_layers(a, 1, mask_a).unwrap();
        let mut da = 0.0f32;
        for _ in 0..80 {
            steer(&mut w, a, Vec2::new(10.0, 0.0));
            steer(&mut w, b, Vec2::new(-10.0, 0.05));
            w.step();
            da = da.max(w.position(a).unwrap().y.abs());
        }
        da
    };
    assert!(run(1) < 1e-3, "A avoided an agent outside its mask");
    assert!(run(u32::MAX) > 1.0, "A did not avoid an agent in its mask");
}

/// An agent that reaches a block's corner exactly at contact distance, pressing up and to
/// the right past it (a state from RVO2's Blocks): `(worst penetration, final position)`.
fn press_past_a_corner(params: StepParams) -> (f32, Vec2) {
    let mut w = World::new(params).unwrap();
    w.set_agent_defaults(AgentParams::RVO2_BLOCKS).unwrap();
    w.add_obstacle(
        &[
            Vec2::new(10.0, -40.0),
            Vec2::new(40.0, -40.0),
            Vec2::new(40.0, -10.0),
            Vec2::new(10.0, -10.0),
        ],
        ObstacleKind::Solid,
    )
    .unwrap();
    let a = w.add_agent(Vec2::new(9.99655, -42.0)).unwrap();
    w.set_velocity(a, Vec2::new(0.026431315, -0.000092110364))
        .unwrap();
    run_near_obstacles(&mut w, a, Vec2::new(55.0, 95.0), 40)
}

#[test]
fn an_agent_pressing_past_a_corner_does_not_cut_into_it() {
    // RVO2 itself (checked through its Python binding, same start) cuts 0.2375 m into the
    // block and ends at (13.027955, -41.762486); RVO2 mode does the same.
    let (worst, end) = press_past_a_corner(StepParams::rvo2(0.25));
    assert!(
        (worst - 0.2375).abs() < 1e-3,
        "RVO2 mode penetrates {worst}"
    );
    assert!(
        end.distance(Vec2::new(13.027955, -41.762486)) < 1e-4,
        "{end}"
    );
    // Throng mode stays out and still slides along the block.
    let (worst, end) = press_past_a_corner(StepParams {
        time_step: 0.25,
        ..StepParams::default()
    });
    assert!(worst < 1e-3, "entered the block by {worst}");
    assert!(end.x > 12.0, "stopped at {end}");
}

#[test]
fn an_agent_that_would_cross_an_edge_in_one_step_is_held_outside() {
    // A fast agent with a short obstacle horizon and a long step: ORCA's own velocity
    // carries it 0.22 m into the square; Throng mode holds it a radius away instead.
    let run = |params: StepParams| {
        let mut w = World::new(params).unwrap();
        w.set_agent_defaults(AgentParams {
            radius: 0.5,
            max_speed: 5.0,
            time_horizon_obst: 0.1,
            ..AgentParams::default()
        })
        .unwrap();
        w.add_obstacle(
            &[
                Vec2::new(0.0, -5.0),
                Vec2::new(10.0, -5.0),
                Vec2::new(10.0, 5.0),
                Vec2::new(0.0, 5.0),
            ],
            ObstacleKind::Solid,
        )
        .unwrap();
        let a = w.add_agent(Vec2::new(-0.58, 0.0)).unwrap();
        w.set_pref_velocity(a, Vec2::new(5.0, 0.0)).unwrap();
        w.step();
        w.position(a).unwrap()
    };
    let rvo2 = run(StepParams::rvo2(1.0));
    assert!(rvo2.x > 0.0, "RVO2 mode stays out: {rvo2}");
    let throng = run(StepParams {
        time_step: 1.0,
        ..StepParams::default()
    });
    assert!(throng.x <= -0.5 + 1e-4, "entered the square: {throng}");
}

#[test]
fn an_agent_pressed_into_a_gap_narrower_than_itself_enters_neither_side() {
    // Two boxes 0.1 m apart; the agent (0.5 m radius) walks straight at the gap.
    let mut w = wall_world();
    for (x0, x1) in [(-5.0, -0.05), (0.05, 5.0)] {
        w.add_obstacle(
            &[
                Vec2::new(x0, 0.0),
                Vec2::new(x1, 0.0),
                Vec2::new(x1, 10.0),
                Vec2::new(x0, 10.0),
            ],
            ObstacleKind::Solid,
        )
        .unwrap();
    }
    let a = w.add_agent(Vec2::new(0.0, -2.0)).unwrap();
    for _ in 0..200 {
        steer(&mut w, a, Vec2::new(0.0, 20.0));
        w.step();
        let p = w.position(a).unwrap();
        assert!(!w.obstacles().contains_point(p), "inside a box at {p}");
    }
}

/// Steps until `agent` is within `radius` of `goal` (walking at up to `speed`), or `limit`
/// steps; returns the steps taken, if it got there.
fn steps_to_goal(
    world: &mut World,
    agent: AgentHandle,
    goal: Vec2,
    speed: f32,
    limit: usize,
) -> Option<usize> {
    for step in 0..limit {
        let to_goal = goal - world.position(agent).unwrap();
        if to_goal.length() <= 0.5 {
            return Some(step);
        }
        world
            .set_pref_velocity(agent, to_goal.clamp_length_max(speed))
            .unwrap();
        world.step();
    }
    None
}

#[test]
fn the_right_hand_bias_never_pins_an_agent_sliding_along_a_wall() {
    // An agent slides along the top of a block towards a goal below it, while another agent
    // stands beside the block. A bias applied against the slide cancels it exactly where the
    // goal direction's slope equals the bias, and the agent stayed there for ever.
    let run = |rvo2: bool| {
        let mut w = steersuite_world(rvo2, 1.729);
        w.add_obstacle(
            &[
                Vec2::new(-1.5, -2.5),
                Vec2::new(-0.5, -2.5),
                Vec2::new(-0.5, 0.5),
                Vec2::new(-1.5, 0.5),
            ],
            ObstacleKind::Solid,
        )
        .unwrap();
        let a = w.add_agent(Vec2::new(-1.4, 1.0)).unwrap();
        w.add_agent(Vec2::new(-2.0, -1.2)).unwrap();
        steps_to_goal(&mut w, a, Vec2::new(0.0, -10.0), 1.3, 3000)
    };
    let rvo2 = run(true).expect("RVO2 mode arrives");
    let throng = run(false).expect("Throng mode arrives");
    assert!(
        throng < 2 * rvo2,
        "Throng mode took {throng} steps, RVO2 mode {rvo2}"
    );
}

#[test]
fn symmetric_encounters_still_resolve_with_the_bias() {
    // Head-on, exactly on one line, and four agents meeting at a point: without the bias
    // ORCA's symmetry stops them face to face; with it they pass.
    for directions in [
        vec![Vec2::X, -Vec2::X],
        vec![Vec2::X, -Vec2::X, Vec2::Y, -Vec2::Y],
    ] {
        let mut w = world(0.1);
        w.set_agent_defaults(AgentParams {
            radius: 0.5,
            max_speed: 1.5,
            neighbor_dist: 10.0,
            max_neighbors: 10,
            time_horizon: 3.0,
            time_horizon_obst: 1.0,
            ..Default::default()
        })
        .unwrap();
        let agents: Vec<(AgentHandle, Vec2)> = directions
            .iter()
            .map(|d| (w.add_agent(-*d * 6.0).unwrap(), *d * 6.0))
            .collect();
        for _ in 0..400 {
            for &(h, g) in &agents {
                let to = g - w.position(h).unwrap();
                w.set_pref_velocity(h, to.clamp_length_max(1.2)).unwrap();
            }
            w.step();
        }
        for &(h, g) in &agents {
            let p = w.position(h).unwrap();
            assert!(
                p.distance(g) < 0.5,
                "{} agents: one stopped at {p}",
                directions.len()
            );
        }
    }
}

/// The agents of the SteerSuite imports that exposed the step's failures: 0.5 m, 0.05 s
/// steps, 2 s horizons.
fn steersuite_world(rvo2: bool, max_speed: f32) -> World {
    let mut w = World::new(StepParams {
        time_step: 0.05,
        rvo2_compatible: rvo2,
        ..StepParams::default()
    })
    .unwrap();
    w.set_agent_defaults(AgentParams {
        radius: 0.5,
        max_speed,
        neighbor_dist: 10.0,
        max_neighbors: 10,
        time_horizon: 2.0,
        time_horizon_obst: 2.0,
        ..Default::default()
    })
    .unwrap();
    w
}

fn all_finite(w: &World) -> bool {
    w.positions()
        .iter()
        .chain(w.velocities())
        .all(|v| v.is_finite())
}

#[test]
fn an_agent_among_three_boxes_never_fails_the_linear_program() {
    // One agent and three unit boxes: the fallback program once failed on an obstacle line
    // and sliced a reversed range (SteerSuite's forest, office-complex, scenarioSpace).
    for rvo2 in [false, true] {
        let mut w = steersuite_world(rvo2, 2.02276);
        for [x, y] in [[-2.0, -1.0], [0.0, -2.0], [1.0, 0.0]] {
            let (x, y) = (x as f32, y as f32);
            let square = [
                Vec2::new(x, y),
                Vec2::new(x + 1.0, y),
                Vec2::new(x + 1.0, y + 1.0),
                Vec2::new(x, y + 1.0),
            ];
            w.add_obstacle(&square, ObstacleKind::Solid).unwrap();
        }
        let a = w.add_agent(Vec2::new(3.310215, -2.427373)).unwrap();
        let goal = Vec2::new(-2.795862, 2.078198);
        for _ in 0..2000 {
            let to_goal = goal - w.position(a).unwrap();
            if to_goal.length() <= 0.5 {
                break;
            }
            w.set_pref_velocity(a, to_goal.clamp_length_max(1.520873))
                .unwrap();
            w.step();
            assert!(all_finite(&w), "rvo2 {rvo2}: {:?}", w.position(a));
        }
    }
}

#[test]
fn agents_a_hair_apart_separate_without_a_nan() {
    // Three agents 1e-30 m apart (distances that underflow when squared) and two exactly
    // coincident: every step stays finite, and Throng mode's separation parts them.
    for rvo2 in [false, true] {
        let mut w = steersuite_world(rvo2, 1.3);
        let starts = [
            Vec2::ZERO,
            Vec2::new(1e-30, 0.0),
            Vec2::new(0.0, 1e-30),
            Vec2::new(5.0, 5.0),
            Vec2::new(5.0, 5.0),
        ];
        for p in starts {
            w.add_agent(p).unwrap();
        }
        for step in 0..60 {
            w.step();
            assert!(
                all_finite(&w),
                "rvo2 {rvo2}, step {step}: {:?}",
                w.positions()
            );
        }
        if !rvo2 {
            let p = w.positions();
            let mut closest = f32::INFINITY;
            for i in 0..p.len() {
                for j in 0..i {
                    closest = closest.min(p[i].distance(p[j]));
                }
            }
            assert!(closest > 0.9, "still overlapping: {closest} m apart");
        }
    }
}

#[test]
fn a_locked_player_crossing_an_oncoming_crowd_keeps_its_path_exactly() {
    // The player walks along y = 0 at 1.2 m/s through 30 agents coming the other way;
    // locked, it deviates by nothing, and the crowd takes all of the avoidance.
    for rvo2 in [false, true] {
        let mut w = steersuite_world(rvo2, 1.5);
        let player = w
            .add_agent_with(
                Vec2::new(-8.0, 0.0),
                &AgentParams {
                    locked: true,
                    ..*w.agent_defaults()
                },
            )
            .unwrap();
        let mut crowd = Vec::new();
        for k in 0..30 {
            let p = Vec2::new(4.0 + (k / 6) as f32 * 1.3, -3.0 + (k % 6) as f32 * 1.2);
            crowd.push(w.add_agent(p).unwrap());
        }
        let command = Vec2::new(1.2, 0.0);
        let mut expected = w.position(player).unwrap();
        let mut closest = f32::INFINITY;
        for _ in 0..300 {
            w.set_pref_velocity(player, command).unwrap();
            for &c in &crowd {
                let ahead = w.position(c).unwrap() - Vec2::new(20.0, 0.0);
                steer(&mut w, c, ahead);
            }
            w.step();
            expected += command * 0.05;
            let p = w.position(player).unwrap();
            assert_eq!(p, expected, "rvo2 {rvo2}: the player left its path");
            for &c in &crowd {
                closest = closest.min(w.position(c).unwrap().distance(p));
            }
        }
        assert!(all_finite(&w));
        // The crowd made way, in both modes: nobody pressed into the player by more than
        // 1 % of the radius sum.
        assert!(
            closest > 0.99,
            "rvo2 {rvo2}: an agent came within {closest} m of the player"
        );
    }
}

#[test]
fn a_kinematic_agent_is_where_the_game_puts_it_and_the_crowd_avoids_it() {
    // The game drives a kinematic agent along y = 0 at 1.2 m/s by setting its position and
    // velocity each frame; the step never moves it or changes its velocity, and the crowd
    // coming the other way avoids it from that velocity.
    for rvo2 in [false, true] {
        let mut w = steersuite_world(rvo2, 1.5);
        let bot = w
            .add_agent_with(
                Vec2::new(-8.0, 0.0),
                &AgentParams {
                    kinematic: true,
                    ..*w.agent_defaults()
                },
            )
            .unwrap();
        let mut crowd = Vec::new();
        for k in 0..30 {
            let p = Vec2::new(4.0 + (k / 6) as f32 * 1.3, -3.0 + (k % 6) as f32 * 1.2);
            crowd.push(w.add_agent(p).unwrap());
        }
        let velocity = Vec2::new(1.2, 0.0);
        let mut closest = f32::INFINITY;
        for frame in 0..300 {
            let at = Vec2::new(-8.0 + 0.06 * frame as f32, 0.0);
            w.set_position(bot, at).unwrap();
            w.set_velocity(bot, velocity).unwrap();
            // A preferred velocity the step must ignore.
            w.set_pref_velocity(bot, Vec2::new(0.0, 2.0)).unwrap();
            for &c in &crowd {
                let ahead = w.position(c).unwrap() - Vec2::new(20.0, 0.0);
                steer(&mut w, c, ahead);
            }
            w.step();
            assert_eq!(
                w.position(bot).unwrap(),
                at,
                "rvo2 {rvo2}: the step moved it"
            );
            assert_eq!(w.velocity(bot).unwrap(), velocity, "rvo2 {rvo2}");
            for &c in &crowd {
                closest = closest.min(w.position(c).unwrap().distance(at));
            }
        }
        assert!(all_finite(&w));
        assert!(
            closest > 0.97,
            "rvo2 {rvo2}: an agent came within {closest} m"
        );
    }
}

#[test]
fn a_paused_agent_stands_still_is_avoided_as_static_and_resumes() {
    for rvo2 in [false, true] {
        let mut w = steersuite_world(rvo2, 1.5);
        let paused = w.add_agent(Vec2::new(0.0, 0.0)).unwrap();
        w.set_pref_velocity(paused, Vec2::new(1.0, 0.0)).unwrap();
        w.step();
        assert!(w.velocity(paused).unwrap().x > 0.0);
        w.set_paused(paused, true).unwrap();
        assert_eq!(w.velocity(paused).unwrap(), Vec2::ZERO, "stopped at once");
        let at = w.position(paused).unwrap();
        // Ten agents walk straight through where it stands.
        let walkers: Vec<_> = (0..10)
            .map(|k| {
                w.add_agent(Vec2::new(-10.0 - 1.2 * k as f32, 0.05 * (k % 3) as f32))
                    .unwrap()
            })
            .collect();
        let mut closest = f32::INFINITY;
        for _ in 0..600 {
            w.set_pref_velocity(paused, Vec2::new(1.0, 0.0)).unwrap();
            for &a in &walkers {
                w.set_pref_velocity(a, Vec2::new(1.0, 0.0)).unwrap();
            }
            w.step();
            assert_eq!(
                w.position(paused).unwrap(),
                at,
                "rvo2 {rvo2}: a paused agent moved"
            );
            assert_eq!(w.velocity(paused).unwrap(), Vec2::ZERO);
            for &a in &walkers {
                closest = closest.min(w.position(a).unwrap().distance(at));
            }
        }
        // They went round it, and past.
        assert!(
            closest > 0.97,
            "rvo2 {rvo2}: a walker came within {closest} m"
        );
        assert!(
            walkers.iter().all(|&a| w.position(a).unwrap().x > 2.0),
            "rvo2 {rvo2}"
        );
        w.set_paused(paused, false).unwrap();
        w.step();
        assert!(w.position(paused).unwrap().x > at.x, "it resumes");
    }
}
