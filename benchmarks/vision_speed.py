"""Simulated camera speed: CPU time per image of `Vision.observe` on a real match's images.

Plays one seeded match of two rUNSWift teams (realistic world, so one camera at a time,
occlusion and clutter) and records every image each robot's vision took: its inputs, and
each vision's random state at its first image. Then replays all images, in their order,
through fresh `Vision` objects in that state, ``--rounds`` times, and reports the median
CPU time (`time.process_time`) per image. Before timing, the first replay is checked to give
exactly the sightings the match saw (the same work, the same draws).

To compare two versions of the code, run the script with each on ``PYTHONPATH``, taking
turns (the machine is shared): it uses only the public API of `.sim.vision`.

Usage: python benchmarks/vision_speed.py [--half-seconds 15] [--rounds 5] [--seed 0] [--json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import play_match, runswift_robot
from taskhier.domains.soccer.sim.vision import Camera, Noise, Sighting, Vision, WorldObject

#: One image: which vision took it, its positional and keyword arguments, what it saw.
Image = tuple[int, tuple[Any, ...], dict[str, Any], list[Sighting]]
#: Per vision: its random state at its first image, its camera, noise and post_sides.
Eyes = tuple[Any, Camera, Noise, str]


def record(half_seconds: float, seed: int) -> tuple[list[Eyes], list[Image]]:
    """Play the match with `Vision.observe` wrapped to keep every image."""
    eyes: dict[int, tuple[int, Eyes]] = {}
    images: list[Image] = []
    observe = Vision.observe

    def keep(
        self: Vision, pose: Any, yaw: float, pitch: float, things: Sequence[WorldObject], **kw: Any
    ) -> list[Sighting]:
        if id(self) not in eyes:
            state = self.rng.bit_generator.state
            eyes[id(self)] = (len(eyes), (state, self.camera, self.noise, self.post_sides))
        seen = observe(self, pose, yaw, pitch, things, **kw)
        images.append((eyes[id(self)][0], (pose, yaw, pitch, list(things)), kw, list(seen)))
        return seen

    Vision.observe = keep  # type: ignore[method-assign, assignment]
    try:
        play_match(
            runswift_robot, runswift_robot, rules=MatchRules(half_seconds=half_seconds), seed=seed
        )
    finally:
        Vision.observe = observe  # type: ignore[method-assign]
    return [e for _, e in sorted(eyes.values(), key=lambda pair: pair[0])], images


def fresh(eyes: list[Eyes]) -> list[Vision]:
    """New visions in the states the match's were in at their first images."""
    out = []
    for state, camera, noise, post_sides in eyes:
        rng = np.random.default_rng()
        rng.bit_generator.state = state
        out.append(Vision(rng, camera, noise, post_sides=post_sides))
    return out


def different(eyes: list[Eyes], images: list[Image]) -> int:
    """How many of ``images`` come out different when taken again."""
    visions = fresh(eyes)
    return sum(visions[i].observe(*args, **kw) != seen for i, args, kw, seen in images)


def timed(eyes: list[Eyes], images: list[Image]) -> float:
    """CPU seconds to take all ``images`` again."""
    visions = fresh(eyes)
    started = time.process_time()
    for index, args, kw, _ in images:
        visions[index].observe(*args, **kw)
    return time.process_time() - started


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--half-seconds", type=float, default=15.0)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    eyes, images = record(args.half_seconds, args.seed)
    changed = different(eyes, images)
    if changed:
        raise SystemExit(f"{changed} of {len(images)} replayed images differ from the match")
    times = [timed(eyes, images) for _ in range(args.rounds)]
    per_image = 1e6 * statistics.median(times) / len(images)
    if args.json:
        print(json.dumps({"images": len(images), "vision_us_per_image": round(per_image, 2)}))
    else:
        print(f"{len(images)} images, median of {args.rounds} rounds: {per_image:.1f} µs CPU each")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
