#!/usr/bin/env python3
"""Generate RVO2's answers to line-of-sight queries, for Throng's visibility tests.

What it makes
-------------
Runs RVO2 itself (the PyPI binding ``pyrvo`` 0.4.3, RVO2 2.0.3, single precision) on a
few obstacles -- a 2 m square, a triangle, an L-shaped (non-convex) block and a
two-vertex wall, all counter-clockwise as RVO2 wants them -- and asks
``queryVisibility(q1, q2, radius)`` for segments of two kinds:

* hand-made cases on the obstacles' corners and edges: through opposite corners, along a
  diagonal from corner to corner, grazing one corner, ending on an edge, running along an
  edge's line, passing a corner at exactly the radius;
* random segments in the square [-4, 8] x [-4, 8], with radius 0 or 0.25.

It writes ``tests/data/rvo2/visibility.csv`` with columns
``x1,y1,x2,y2,radius,visible`` (1 visible, 0 blocked), every number the shortest
decimal that reads back as the same float32, and ``tests/data/rvo2/visibility_obstacles.csv``
with one obstacle per line as ``x,y;x,y;...``.

Reproduce with::

    pip install --no-deps pyrvo==0.4.3
    python3 tools/rvo2_reference/visibility.py
"""

import random
import struct
from pathlib import Path

import pyrvo

OBSTACLES = [
    [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)],
    [(4.0, 0.0), (6.0, 0.0), (5.0, 2.0)],
    [(0.0, 4.0), (3.0, 4.0), (3.0, 5.0), (1.0, 5.0), (1.0, 7.0), (0.0, 7.0)],
    [(4.0, 4.0), (6.0, 6.0)],
]

HAND_MADE = [
    # Through the square's opposite corners, and its other diagonal.
    ((-1.0, -1.0), (3.0, 3.0)),
    ((-1.0, 3.0), (3.0, -1.0)),
    # Along a diagonal, corner to corner.
    ((0.0, 0.0), (2.0, 2.0)),
    # Grazing one corner from outside.
    ((-1.0, 1.0), (1.0, -1.0)),
    ((1.0, -1.0), (3.0, 1.0)),
    # Ending on an edge, from outside.
    ((1.0, -1.0), (1.0, 0.0)),
    # Along an edge's line, beyond it and over it.
    ((-1.0, 0.0), (3.0, 0.0)),
    ((2.5, 0.0), (3.5, 0.0)),
    # Past a corner, clear.
    ((-1.0, -0.5), (3.0, -0.5)),
    ((-1.0, 2.5), (3.0, 2.5)),
    # The triangle's apex, grazed and crossed.
    ((4.0, 2.0), (6.0, 2.0)),
    ((5.0, 3.0), (5.0, 1.0)),
    # The L's reflex corner.
    ((2.0, 6.0), (0.5, 4.5)),
    ((3.0, 6.0), (1.0, 4.0)),
    # The wall: across, through an end, along it.
    ((4.0, 6.0), (6.0, 4.0)),
    ((3.0, 3.0), (7.0, 7.0)),
    ((6.0, 6.0), (7.0, 5.0)),
    ((3.0, 4.0), (4.0, 5.0)),
]


def f32(v: float) -> float:
    return struct.unpack("f", struct.pack("f", v))[0]


def text(v: float) -> str:
    """The shortest decimal that reads back as the same float32."""
    v = f32(v)
    for digits in range(1, 12):
        s = f"{v:.{digits}g}"
        if f32(float(s)) == v:
            return s
    return repr(v)


def main() -> None:
    sim = pyrvo.RVOSimulator()
    for o in OBSTACLES:
        sim.add_obstacle(o)
    sim.process_obstacles()
    rng = random.Random(20261215)
    queries = []
    for (a, b) in HAND_MADE:
        for radius in (0.0, 0.25):
            queries.append((a, b, radius))
    for _ in range(3000):
        a = (f32(rng.uniform(-4, 8)), f32(rng.uniform(-4, 8)))
        b = (f32(rng.uniform(-4, 8)), f32(rng.uniform(-4, 8)))
        queries.append((a, b, rng.choice((0.0, 0.25))))
    out = Path(__file__).resolve().parents[2] / "tests" / "data" / "rvo2"
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "visibility.csv", "w") as f:
        f.write("x1,y1,x2,y2,radius,visible\n")
        for (a, b, r) in queries:
            seen = sim.query_visibility(a, b, r)
            f.write(",".join(text(v) for v in (*a, *b, r)) + f",{int(bool(seen))}\n")
    with open(out / "visibility_obstacles.csv", "w") as f:
        for o in OBSTACLES:
            f.write(";".join(f"{text(x)},{text(y)}" for x, y in o) + "\n")
    print(f"{len(queries)} queries written to {out / 'visibility.csv'}")


if __name__ == "__main__":
    main()
