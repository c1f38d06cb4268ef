"""Cost of the perception filters: microseconds per predict and per update call.

Cases (sightings come from the simulator's vision, seeded, generated before timing):

  ball.predict standing    BallTracker.predict(0.01) on a settled track
  ball.predict walking     the same with odometry (forward, left and turn all non-zero)
  ball.update              BallTracker.update(distance, bearing), a ball 1.5 m away
  ball.frame clutter       a camera frame's worth while walking (3 predicts, back and forth)
                           and the ball's sighting, plus in 20 % of the frames a false ball
                           somewhere in the image (tentative tracks come and go)
  localiser.predict        Localiser.predict(odometry): adds to the pending motion
  localiser.update         Localiser.update(sightings), 2 posts, standing (nothing to move)
  localiser.frame          a camera frame's worth while walking: 3 predicts, then an update
                           that first moves the particles (back and forth, so the robot stays
                           where the sightings were taken); 2 posts
  localiser.update 10      update with 10 sightings: 2 posts, an X corner, 7 line points
  localiser.frame 10       the walking frame with those 10 sightings
  localiser.update moved   derived: localiser.frame − 3 × localiser.predict (and for 10)

All localiser cases use 200 particles and the full field map (posts, lines, corners, circle).

Timing: each case is warmed up, then the cases take turns running batches sized to about
``--batch-ms`` (interleaved, so drift and noise hit all cases alike); the median over the
batches is reported. GC runs between batches, not within them.

Usage: python benchmarks/perception_filters.py [--quick] [--json]
"""

from __future__ import annotations

import argparse
import gc
import json
import platform
import statistics
import sys
import time
from collections.abc import Callable
from itertools import cycle, islice
from typing import Any

import numpy as np

from taskhier.domains.soccer.nao.sway import SLIP
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import TICK
from taskhier.domains.soccer.sim.vision import Sighting, Vision, WorldObject
from taskhier.perception import (
    FEATURE_NOISE,
    POST_NOISE,
    BallTracker,
    Localiser,
    SensorNoise,
    field_map,
)

Run = Callable[[int], int]
"""Runs a case ``n`` times; returns the nanoseconds spent."""

WALKING = (0.005, 0.001, 0.01)
KICKOFF = (-0.6, 0.0, 0.0)
MAP = field_map(DEFAULT_FIELD)


def ball_sightings(count: int) -> list[tuple[float, float]]:
    vision = Vision(np.random.default_rng(0))
    ball = WorldObject("ball", "ball", 1.5, 0.3, 0.0, 0.065)
    out: list[tuple[float, float]] = []
    while len(out) < count:
        out += [(s.distance, s.bearing) for s in vision.observe((0, 0, 0), 0.0, 0.0, [ball])]
    return out


def noisy(
    rng: np.random.Generator, kind: str, ident: str, x: float, y: float, noise: SensorNoise
) -> Sighting:
    """A sighting of the field point (x, y) from the kick-off spot, with the vision's noise."""
    dx, dy = x - KICKOFF[0], y - KICKOFF[1]
    distance = float(np.hypot(dx, dy))
    sigma = noise.base + noise.per_metre * distance
    return Sighting(
        kind,
        ident,
        distance + float(rng.normal(0.0, sigma)),
        float(np.arctan2(dy, dx)) - KICKOFF[2] + float(rng.normal(0.0, noise.bearing)),
    )


def post_frames(count: int, features: bool = False) -> list[list[Sighting]]:
    """Frames from the kick-off spot facing the yellow goal: both its posts (side unknown),
    and with ``features`` the near circle crossing and 7 points on the halfway line and the
    circle (10 sightings)."""
    rng = np.random.default_rng(1)
    out: list[list[Sighting]] = []
    for _ in range(count):
        seen = [
            noisy(rng, "post", "yellow", x, y, POST_NOISE)
            for x, y in MAP.post_candidates("yellow", None)
        ]
        if features:
            seen.append(noisy(rng, "corner", "X", 0.0, 0.625, FEATURE_NOISE))
            for y in (-0.9, -0.3, 0.3, 0.9):
                seen.append(noisy(rng, "line", "", 0.0, y, FEATURE_NOISE))
            for angle in (2.4, 3.1, 3.8):
                point = (0.625 * np.cos(angle), 0.625 * np.sin(angle))
                seen.append(noisy(rng, "line", "", *point, FEATURE_NOISE))
        out.append(seen)
    return out


def settled_tracker(sightings: list[tuple[float, float]]) -> BallTracker:
    tracker = BallTracker()
    for distance, bearing in sightings[:30]:
        tracker.predict(3 * TICK)
        tracker.update(distance, bearing)
    return tracker


def localiser() -> Localiser:
    result = Localiser(MAP, rng=0)
    result.reset(KICKOFF, spread=0.1, heading_spread=0.05)
    return result


# --------------------------------------------------------------------------- cases
def ball_predict(odometry: tuple[float, float, float]) -> Run:
    predict = settled_tracker(ball_sightings(30)).predict

    def run(n: int) -> int:
        start = time.perf_counter_ns()
        for _ in range(n):
            predict(TICK, odometry, SLIP)
        return time.perf_counter_ns() - start

    return run


def ball_update() -> Run:
    sightings = ball_sightings(600)
    tracker = settled_tracker(sightings)

    def run(n: int) -> int:
        update = tracker.update
        batch = list(islice(cycle(sightings), n))
        start = time.perf_counter_ns()
        for distance, bearing in batch:
            update(distance, bearing)
        return time.perf_counter_ns() - start

    return run


def ball_frame_clutter() -> Run:
    sightings = ball_sightings(600)
    rng = np.random.default_rng(2)
    frames: list[list[tuple[float, float]]] = []
    for seen in sightings:
        frame = [seen]
        if rng.random() < 0.2:
            frame.append((float(rng.uniform(0.3, 5.0)), float(rng.uniform(-0.42, 0.42))))
        frames.append(frame)
    tracker = settled_tracker(sightings)
    ahead = WALKING
    back = (-WALKING[0], -WALKING[1], -WALKING[2])

    def run(n: int) -> int:
        predict, update = tracker.predict, tracker.update
        batch = list(islice(cycle(frames), 2 * n))
        start = time.perf_counter_ns()
        for index in range(0, 2 * n, 2):
            predict(TICK, ahead, SLIP)
            predict(TICK, back, SLIP)
            predict(TICK, ahead, SLIP)
            for distance, bearing in batch[index]:
                update(distance, bearing)
            predict(TICK, back, SLIP)
            predict(TICK, ahead, SLIP)
            predict(TICK, back, SLIP)
            for distance, bearing in batch[index + 1]:
                update(distance, bearing)
        return (time.perf_counter_ns() - start) // 2

    return run


def localiser_predict() -> Run:
    predict = localiser().predict

    def run(n: int) -> int:
        start = time.perf_counter_ns()
        for _ in range(n):
            predict(WALKING, SLIP)
        return time.perf_counter_ns() - start

    return run


def localiser_update(features: bool = False) -> Run:
    frames = post_frames(600, features)
    update = localiser().update

    def run(n: int) -> int:
        batch = list(islice(cycle(frames), n))
        start = time.perf_counter_ns()
        for frame in batch:
            update(frame)
        return time.perf_counter_ns() - start

    return run


def localiser_frame(features: bool = False) -> Run:
    frames = post_frames(600, features)
    filt = localiser()
    ahead = WALKING
    back = (-WALKING[0], -WALKING[1], -WALKING[2])

    def run(n: int) -> int:
        predict, update = filt.predict, filt.update
        batch = list(islice(cycle(frames), 2 * n))
        start = time.perf_counter_ns()
        for index in range(0, 2 * n, 2):
            predict(ahead, SLIP)
            predict(back, SLIP)
            predict(ahead, SLIP)
            update(batch[index])
            predict(back, SLIP)
            predict(ahead, SLIP)
            predict(back, SLIP)
            update(batch[index + 1])
        return (time.perf_counter_ns() - start) // 2

    return run


# --------------------------------------------------------------------------- timing
def warm_up(run: Run, seconds: float) -> float:
    """Run for about ``seconds``; the estimated ns per call."""
    n, spent, done = 8, 0, 0
    while spent < seconds * 1e9:
        spent += run(n)
        done += n
        n *= 2
    return spent / done


def measure(cases: dict[str, Run], batches: int, batch_s: float, warm_s: float) -> dict[str, Any]:
    sizes = {name: max(1, int(batch_s * 1e9 / warm_up(run, warm_s))) for name, run in cases.items()}
    samples: dict[str, list[float]] = {name: [] for name in cases}
    names = list(cases)
    for b in range(batches):
        for name in names[b % len(names) :] + names[: b % len(names)]:
            gc.collect()
            samples[name].append(cases[name](sizes[name]) / sizes[name] / 1000.0)
    out = {}
    for name, us in samples.items():
        q1, median, q3 = statistics.quantiles(us, n=4)
        out[name] = {
            "median_us": median,
            "p25_us": q1,
            "p75_us": q3,
            "batches": len(us),
            "calls_per_batch": sizes[name],
        }
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--batches", type=int, default=21)
    parser.add_argument("--batch-ms", type=float, default=50.0)
    args = parser.parse_args(argv)
    batches, batch_s = (5, 0.01) if args.quick else (args.batches, args.batch_ms / 1000.0)
    warm_s = 0.05 if args.quick else 0.3

    cases: dict[str, Run] = {
        "ball.predict standing": ball_predict((0.0, 0.0, 0.0)),
        "ball.predict walking": ball_predict(WALKING),
        "ball.update": ball_update(),
        "ball.frame clutter": ball_frame_clutter(),
        "localiser.predict": localiser_predict(),
        "localiser.update": localiser_update(),
        "localiser.frame": localiser_frame(),
        "localiser.update 10": localiser_update(features=True),
        "localiser.frame 10": localiser_frame(features=True),
    }
    results = measure(cases, batches, batch_s, warm_s)
    predict = results["localiser.predict"]["median_us"]
    for suffix in ("", " 10"):
        moved = results[f"localiser.frame{suffix}"]["median_us"] - 3 * predict
        results[f"localiser.update moved{suffix}"] = {"median_us": moved, "derived": True}
    frame = results["localiser.frame 10"]["median_us"]

    report = {
        "benchmark": "perception_filters",
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "platform": platform.platform(),
        "particles": localiser().n,
        "cases": results,
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"perception filters, Python {report['python']}, numpy {report['numpy']}")
    print(f"{'case':<26}{'median µs':>11}{'p25':>9}{'p75':>9}{'calls/batch':>13}")
    for name, r in results.items():
        if r.get("derived"):
            print(f"{name:<26}{r['median_us']:>11.2f}   (derived)")
            continue
        print(
            f"{name:<26}{r['median_us']:>11.2f}{r['p25_us']:>9.2f}{r['p75_us']:>9.2f}"
            f"{r['calls_per_batch']:>13}"
        )
    ball = (
        100 * results["ball.predict walking"]["median_us"]
        + 30 * results["ball.update"]["median_us"]
    )
    per_second = ball + 30 * frame
    print(
        f"one walking robot (100 ticks and 30 camera frames of 10 sightings a second, "
        f"both filters): "
        f"{per_second / 1000:.2f} ms per second, {per_second / 1e4:.2f} % of a core"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
