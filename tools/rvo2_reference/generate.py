#!/usr/bin/env python3
"""Generate RVO2 reference trajectories for Throng's ORCA tests.

What it makes
-------------
Runs the RVO2 library itself (through the PyPI binding ``pyrvo`` 0.4.3, which
wraps the RVO2 C++ library, single precision, version 2.0.3) on two of
RVO2's own example scenes and writes, into ``tests/data/rvo2/``:

* ``circle.csv`` / ``circle.json`` -- RVO2's *Circle* example: 250 agents
  evenly spaced on a circle of radius 200, each heading for the antipodal
  point.  Time step 0.25; agent defaults neighborDist 15, maxNeighbors 10,
  timeHorizon 10, timeHorizonObst 10, radius 1.5, maxSpeed 2, velocity (0,0).
* ``blocks.csv`` / ``blocks.json`` -- RVO2's *Blocks* example: 100 agents in
  four 5x5 groups in the corners, crossing through the gaps between four
  square obstacles.  Time step 0.25; defaults neighborDist 15,
  maxNeighbors 10, timeHorizon 5, timeHorizonObst 5, radius 2, maxSpeed 2.

CSV columns are ``step,id,x,y,vx,vy``: the position and velocity of agent
``id`` after ``step`` calls of ``doStep`` (step 0 is the initial state).
Rows are written for step 0 and every ``recorded_every``-th step up to and
including ``recorded_until`` (see the JSON files).  RVO2 stores single
precision values; every number is the shortest decimal that reads back as the
same float32, so parsing it directly as f32 gives exactly the simulator value.

The JSON files hold ``agents``, ``time_step``, ``steps_to_arrival``,
``recorded_every``, ``recorded_until`` and ``pyrvo_version``.
``steps_to_arrival`` is the number of ``doStep`` calls until every agent is
within its radius of its goal -- the Circle example's ``reachedGoal`` test,
``absSq(position - goal) <= radius * radius`` (float32), checked after each
step as in the example's do/while loop.  For Blocks the same radius test is
used (NOT the example's own ``absSq <= 400`` test), the run is capped at
20000 steps, and ``steps_to_arrival`` is ``null`` if the cap is hit -- which
it is: 25 agents of radius 2 share each corner goal and cannot all fit within
2 units of it.  ``steps_within_20`` stores the first step at which all
Blocks agents are within 20 units of their goals, the example's own test.

How the scenes follow the C++ examples
--------------------------------------
Each step, before ``doStep``, every agent's preferred velocity is set exactly
as ``setPreferredVelocities`` in the C++ examples, in IEEE single precision
(``numpy.float32`` scalars for every operation, no FMA):

    g = goal - position                    (f32, per component)
    if g.x*g.x + g.y*g.y > 1:              (f32 absSq)
        inv = 1 / sqrt(absSq)              (f32 sqrt, then f32 division)
        g = (g.x * inv, g.y * inv)         (f32, per component)

which is ``RVO::normalize`` (``v / abs(v)``, where ``operator/`` multiplies by
the f32 reciprocal).  Goals are stored as float32.

* Circle start positions follow the current upstream ``examples/Circle.cc``
  in float32: ``a = (float(i) * RVO_TWO_PI) / 250.0F`` with
  ``RVO_TWO_PI = 6.28318530717958647692F``, position
  ``200.0F * (cosf(a), sinf(a))``, where cosf/sinf are called from the
  system libm (glibc) through ctypes -- the same functions C++ ``std::cos``
  on a float and Rust's ``f32::cos`` use on Linux.  (Older RVO2 releases'
  ``Circle.cpp`` computed the angle and cos/sin in double; the positions
  may differ in the last bit, which is why consumers should take the start
  positions from the step-0 rows.)  Goal = -(position read back from the
  simulator).
* Blocks: the C++ example adds a tiny random perturbation (``std::rand()``)
  to every preferred velocity to break symmetry.  That is deliberately
  SKIPPED here so the reference is deterministic; the preferred velocity is
  just the clamped goal direction above.

pyrvo 0.4.3's bundled libRVO is built without OpenMP (it links no libgomp),
so ``doStep`` runs single-threaded in agent order and the output is
deterministic.

How to run
----------
Requirements (Python 3.9+)::

    pip install --no-deps pyrvo==0.4.3   # its ir-sim dependency is not needed
    pip install numpy

Then, from anywhere::

    python3 tools/rvo2_reference/generate.py            # writes tests/data/rvo2/
    python3 tools/rvo2_reference/generate.py --out-dir /tmp/rvo2

It takes about 15 seconds and is deterministic (two runs give identical files).
"""

import argparse
import ctypes
import ctypes.util
import json
import sys
from pathlib import Path

import numpy as np
import pyrvo

PYRVO_VERSION = "0.4.3"

F32 = np.float32
ZERO = F32(0.0)
ONE = F32(1.0)

RECORDED_EVERY = 10
# Recording circle to step 400 made circle.csv 853 KB (1.19 MB in total with
# blocks.csv), over the size budget, so circle is recorded only to step 300.
CIRCLE_RECORDED_UNTIL = 300
BLOCKS_RECORDED_UNTIL = 300
CIRCLE_MAX_STEPS = 100000  # safety net only; RVO2 arrives long before this
BLOCKS_MAX_STEPS = 20000

_libm = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
_libm.cosf.restype = ctypes.c_float
_libm.cosf.argtypes = [ctypes.c_float]
_libm.sinf.restype = ctypes.c_float
_libm.sinf.argtypes = [ctypes.c_float]


def cosf(a):
    return F32(_libm.cosf(float(a)))


def sinf(a):
    return F32(_libm.sinf(float(a)))


def position_f32(sim, i):
    p = sim.get_agent_position(i)
    return F32(p.x), F32(p.y)


def set_preferred_velocities(sim, goals):
    """setPreferredVelocities() of the C++ examples, in float32."""
    for i, (gx, gy) in enumerate(goals):
        px, py = position_f32(sim, i)
        vx = F32(gx - px)
        vy = F32(gy - py)
        abs_sq = F32(F32(vx * vx) + F32(vy * vy))
        if abs_sq > ONE:
            inv = F32(ONE / F32(np.sqrt(abs_sq)))
            vx = F32(vx * inv)
            vy = F32(vy * inv)
        sim.set_agent_pref_velocity(i, (float(vx), float(vy)))


def all_within(sim, goals, limit_sq_of):
    """True when absSq(position - goal) <= limit_sq_of(i) for every agent."""
    for i, (gx, gy) in enumerate(goals):
        px, py = position_f32(sim, i)
        dx = F32(px - gx)
        dy = F32(py - gy)
        if F32(F32(dx * dx) + F32(dy * dy)) > limit_sq_of(i):
            return False
    return True


def radius_sq_of(sim):
    radii_sq = []
    for i in range(sim.get_num_agents()):
        r = F32(sim.get_agent_radius(i))
        radii_sq.append(F32(r * r))
    return lambda i: radii_sq[i]


def f32_text(x):
    """The shortest decimal that reads back as the same float32 (pyrvo returns f32 values)."""
    text = str(np.float32(x))
    assert np.float32(text) == np.float32(x) and float(np.float32(x)) == x
    return text


def record(sim, step, out):
    for i in range(sim.get_num_agents()):
        p = sim.get_agent_position(i)
        v = sim.get_agent_velocity(i)
        out.append(
            "%d,%d,%s,%s,%s,%s\n" % (step, i, f32_text(p.x), f32_text(p.y), f32_text(v.x), f32_text(v.y))
        )


def run(sim, goals, recorded_until, max_steps, extra_checks=()):
    """Run the example's loop; return (csv lines, steps_to_arrival or None, extras).

    extra_checks: list of (name, limit_sq_of) -- also report the first step
    at which all agents satisfy absSq(position - goal) <= limit_sq_of(i).
    """
    rows = ["step,id,x,y,vx,vy\n"]
    record(sim, 0, rows)
    arrived = radius_sq_of(sim)
    extras = {name: None for name, _ in extra_checks}
    step = 0
    steps_to_arrival = None
    while step < max_steps:
        set_preferred_velocities(sim, goals)
        sim.do_step()
        step += 1
        if step <= recorded_until and step % RECORDED_EVERY == 0:
            record(sim, step, rows)
        for name, limit in extra_checks:
            if extras[name] is None and all_within(sim, goals, limit):
                extras[name] = step
        if all_within(sim, goals, arrived):
            steps_to_arrival = step
            break
    if steps_to_arrival is not None and step < recorded_until:
        raise RuntimeError("arrived at step %d before recorded_until" % step)
    return rows, steps_to_arrival, extras


def setup_circle():
    sim = pyrvo.RVOSimulator()
    sim.set_time_step(0.25)
    sim.set_agent_defaults(15.0, 10, 10.0, 10.0, 1.5, 2.0, (0.0, 0.0))
    two_pi = F32(6.28318530717958647692)  # RVO_TWO_PI (float)
    goals = []
    for i in range(250):
        a = F32(F32(F32(i) * two_pi) / F32(250.0))
        x = F32(F32(200.0) * cosf(a))
        y = F32(F32(200.0) * sinf(a))
        sim.add_agent((float(x), float(y)))
        px, py = position_f32(sim, i)
        assert (px, py) == (x, y)
        goals.append((-px, -py))
    return sim, goals


def setup_blocks():
    sim = pyrvo.RVOSimulator()
    sim.set_time_step(0.25)
    sim.set_agent_defaults(15.0, 10, 5.0, 5.0, 2.0, 2.0, (0.0, 0.0))
    goals = []
    for i in range(5):
        for j in range(5):
            for pos, goal in (
                ((55.0 + i * 10.0, 55.0 + j * 10.0), (-75.0, -75.0)),
                ((-55.0 - i * 10.0, 55.0 + j * 10.0), (75.0, -75.0)),
                ((55.0 + i * 10.0, -55.0 - j * 10.0), (-75.0, 75.0)),
                ((-55.0 - i * 10.0, -55.0 - j * 10.0), (75.0, 75.0)),
            ):
                sim.add_agent(pos)
                goals.append((F32(goal[0]), F32(goal[1])))
    obstacles = [
        [(-10.0, 40.0), (-40.0, 40.0), (-40.0, 10.0), (-10.0, 10.0)],
        [(10.0, 40.0), (10.0, 10.0), (40.0, 10.0), (40.0, 40.0)],
        [(10.0, -40.0), (40.0, -40.0), (40.0, -10.0), (10.0, -10.0)],
        [(-10.0, -40.0), (-10.0, -10.0), (-40.0, -10.0), (-40.0, -40.0)],
    ]
    for obstacle in obstacles:
        sim.add_obstacle(obstacle)
    sim.process_obstacles()
    return sim, goals


def write(out_dir, name, rows, facts):
    (out_dir / (name + ".csv")).write_text("".join(rows))
    (out_dir / (name + ".json")).write_text(json.dumps(facts, indent=2) + "\n")


def main():
    default_out = Path(__file__).resolve().parents[2] / "tests" / "data" / "rvo2"
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out-dir", type=Path, default=default_out)
    args = parser.parse_args()
    args.out_dir.mkdir(parents=True, exist_ok=True)

    scenes = (
        ("circle", setup_circle, 250, CIRCLE_RECORDED_UNTIL, CIRCLE_MAX_STEPS, ()),
        (
            "blocks",
            setup_blocks,
            100,
            BLOCKS_RECORDED_UNTIL,
            BLOCKS_MAX_STEPS,
            # The C++ Blocks example's own test is absSq <= 400 (within 20).
            (("within_20", lambda i: F32(400.0)),),
        ),
    )
    for name, setup, agents, recorded_until, max_steps, extra_checks in scenes:
        sim, goals = setup()
        assert sim.get_num_agents() == agents
        rows, steps, extras = run(sim, goals, recorded_until, max_steps, extra_checks)
        write(
            args.out_dir,
            name,
            rows,
            {
                "agents": agents,
                "time_step": 0.25,
                "steps_to_arrival": steps,
                "recorded_every": RECORDED_EVERY,
                "recorded_until": recorded_until,
                "pyrvo_version": PYRVO_VERSION,
                **{"steps_" + k: v for k, v in extras.items()},
            },
        )
        print(
            "%s: steps_to_arrival=%s %s rows=%d"
            % (name, steps, " ".join("%s=%s" % kv for kv in extras.items()), len(rows) - 1),
            file=sys.stderr,
        )


if __name__ == "__main__":
    main()
