"""Localiser speed on realistic input: every call the six rUNSWift robots' localisers get in a
match, replayed.

Plays one match of runswift v runswift in the realistic world, recording each robot's
localiser calls in order (construction, resets, per-tick odometry, camera frames, the lazy
estimates and which of them were read, and when), then replays the recording on fresh
localisers for several rounds and reports the CPU time (time.process_time) of each round,
their median, and a digest of every estimate read: two implementations that give the same
digest on the same recording computed the same bits. Run it with another tree's ``src`` on
PYTHONPATH to time that tree's localiser on the same recording (``--load``).

Usage: python benchmarks/localiser_speed.py [--half-seconds 15] [--seed 0] [--rounds 3]
       [--save FILE] [--load FILE] [--particles N] [--json]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pickle
import statistics
import time
from typing import Any, NamedTuple

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import play_match
from taskhier.domains.soccer.runswift import perception
from taskhier.domains.soccer.runswift.team import RunswiftRobot
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.perception import LazyPoseEstimate, Localiser, field_map

Event = tuple[Any, ...]


class Seen(NamedTuple):
    """A recorded sighting, as the localiser reads it."""

    kind: str
    ident: str
    distance: float
    bearing: float
    side: str | None


def record(half_seconds: float, seed: int) -> list[Event]:
    """The localiser calls of one match, in order, each tagged with its localiser's number."""
    events: list[Event] = []
    estimates = 0

    class Read(LazyPoseEstimate):
        """A lazy estimate that notes its first read."""

        def __init__(self, localiser: Localiser, number: int) -> None:
            super().__init__(localiser)
            self.number = number

        def item(self) -> Any:
            if self._value is None:
                events.append(("read", self.number))
            return super().item()

    class Recording(Localiser):
        """A localiser that notes every call it gets."""

        def __init__(self, field: Any, **options: Any) -> None:
            super().__init__(field, **options)
            self.number = sum(1 for e in events if e[0] == "new")
            events.append(("new", self.number, options))

        def reset(self, pose: Any = None, spread: float = 0.2, heading_spread: float = 0.2) -> None:
            if hasattr(self, "number"):
                events.append(("reset", self.number, pose, spread, heading_spread))
            super().reset(pose, spread, heading_spread)

        def predict(self, odometry: tuple[float, float, float], slip: float = 0.9) -> None:
            events.append(("predict", self.number, tuple(odometry), slip))
            super().predict(odometry, slip)

        def update(self, sightings: Any) -> int:
            seen = [Seen(s.kind, s.ident, s.distance, s.bearing, s.side) for s in sightings]
            events.append(("update", self.number, seen))
            return super().update(seen)

        def lazy_estimate(self) -> LazyPoseEstimate:
            nonlocal estimates
            events.append(("lazy", self.number, estimates))
            estimates += 1
            return Read(self, estimates - 1)

    # The robots' perception builds its filters from this module's name for the class.
    original = perception.Localiser  # type: ignore[attr-defined]
    perception.Localiser = Recording  # type: ignore[attr-defined]
    try:
        play_match(
            RunswiftRobot,
            RunswiftRobot,
            rules=MatchRules(half_seconds=half_seconds),
            seed=seed,
            profile="realistic",
        )
    finally:
        perception.Localiser = original  # type: ignore[attr-defined]
    return events


def replay(events: list[Event], particles: int | None = None) -> list[tuple[Any, ...]]:
    """Feed the recorded calls to fresh localisers; every estimate read, in order. With
    ``particles``, each localiser has that many instead of the recorded count."""
    field = field_map(DEFAULT_FIELD)
    filters: dict[int, Localiser] = {}
    pending: dict[int, LazyPoseEstimate] = {}
    read: list[tuple[Any, ...]] = []
    for event in events:
        kind = event[0]
        if kind == "predict":
            filters[event[1]].predict(event[2], event[3])
        elif kind == "update":
            filters[event[1]].update(event[2])
        elif kind == "lazy":
            pending[event[2]] = filters[event[1]].lazy_estimate()
        elif kind == "read":
            read.append(tuple(pending.pop(event[1]).item()))
        elif kind == "reset":
            filters[event[1]].reset(event[2], event[3], event[4])
        else:
            options = dict(event[2])
            if particles is not None:
                options["particles"] = particles
            filters[event[1]] = Localiser(field, **options)
    return read


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--half-seconds", type=float, default=15.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--save", help="write the recording to this file (pickle)")
    parser.add_argument("--load", help="replay this recording instead of playing a match")
    parser.add_argument(
        "--particles",
        type=int,
        help="replay with this many particles per localiser (what a batch of several robots' "
        "filters in one array would cost per call; the digest then differs)",
    )
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.load:
        with open(args.load, "rb") as source:
            events = pickle.load(source)
    else:
        events = record(args.half_seconds, args.seed)
    if args.save:
        with open(args.save, "wb") as sink:
            pickle.dump(events, sink)
    seconds = []
    digest = ""
    reads = 0
    for _ in range(args.rounds):
        started = time.process_time()
        read = replay(events, args.particles)
        seconds.append(time.process_time() - started)
        digest = hashlib.sha256(repr(read).encode()).hexdigest()[:16]
        reads = len(read)
    counts = {kind: sum(1 for e in events if e[0] == kind) for kind in ("predict", "update")}
    out = {
        "robots": sum(1 for e in events if e[0] == "new"),
        "particles": args.particles,
        "ticks": counts["predict"],
        "frames": counts["update"],
        "reads": reads,
        "cpu_seconds": [round(s, 3) for s in seconds],
        "cpu_median": round(statistics.median(seconds), 3),
        "digest": digest,
    }
    if args.json:
        print(json.dumps(out))
    else:
        print(
            f"{out['robots']} localisers, {out['ticks']} ticks, {out['frames']} frames, "
            f"{reads} estimates read: CPU {out['cpu_median']} s (median of "
            f"{out['cpu_seconds']}), digest {digest}"
        )


if __name__ == "__main__":
    main()
