"""Disturbances: on the PLAYING clock, the same for every execution mode, never told."""

from __future__ import annotations

import itertools
import math
import random
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import replace
from typing import Any

import pytest

from taskhier.domains.soccer.comms import DeliveryModel, Report, TeamLink, Transport, decode
from taskhier.domains.soccer.comms.message import PoseReport
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.match import play_match, standing_team
from taskhier.domains.soccer.runswift import RunswiftTeam
from taskhier.domains.soccer.sim.disturbances import (
    BURSTS,
    KIDNAP_DISTANCE,
    KINDS,
    Disturbance,
    DisturbanceRates,
    Disturbances,
    legal_spot,
)
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import TICK, JointCommand, SensorFrame
from taskhier.domains.soccer.sim.world import World

RULES = MatchRules(halves=1, half_seconds=6.0, ready_seconds=1.0, set_seconds=0.5)
#: Every kind about once a second of PLAYING, short bursts: a few seconds show them all.
OFTEN = DisturbanceRates(
    push=1.5, kidnap=1.5, gc_blackout=1.5, team_blackout=1.5, dropout=1.5, burst=(0.5, 1.0)
)


def only(kind: str, interval: float, **settings: Any) -> DisturbanceRates:
    """One kind at ``interval`` s of PLAYING, the others off."""
    settings[kind] = interval
    return replace(DisturbanceRates().only(kind), **settings)


def playing(
    world: World, disturbances: Disturbances, seconds: float
) -> Iterator[dict[str, SensorFrame]]:
    """Step a standing match into PLAYING and on for ``seconds`` of PLAYING, yielding each
    tick's frames as the robots get them."""
    world.start()
    while disturbances.playing < seconds - TICK / 2:
        yield disturbances.step(world, world.step({}))


def test_rates_name_the_kind_or_setting_that_is_wrong() -> None:
    with pytest.raises(ValueError, match="kidnap"):
        DisturbanceRates(kidnap=0.0)
    with pytest.raises(ValueError, match="burst"):
        DisturbanceRates(burst=(3.0, 2.0))
    with pytest.raises(ValueError, match="push_force"):
        DisturbanceRates(push_force=1.0)
    with pytest.raises(ValueError, match="one of push, kidnap"):
        DisturbanceRates().only("earthquake")
    only = DisturbanceRates().only("kidnap")
    assert [k for k in KINDS if only.interval(k) is not None] == ["kidnap"]


def test_disturbances_fall_due_on_the_playing_clock_only() -> None:
    world = World(seed=3, rules=RULES)
    disturbances = Disturbances(3, OFTEN)
    ticks = 0
    for _ in playing(world, disturbances, 4.0):
        before = len(disturbances.events)
        ticks += world.gc.state is GameState.PLAYING
        for event in disturbances.events[before:]:
            assert world.gc.state is GameState.PLAYING
            assert disturbances.playing - TICK < event.playing <= disturbances.playing + 1e-9
            assert event.time == world.time
        assert disturbances.playing == pytest.approx(ticks * TICK)
    events = disturbances.events
    assert {e.kind for e in events} == set(KINDS)
    assert all(e.target in ("A1", "A2", "A3") for e in events if e.kind != "team_blackout")
    assert all(e.target == "A" for e in events if e.kind == "team_blackout")
    for kind in BURSTS:  # one robot's bursts of a kind never overlap
        for target in {e.target for e in events if e.kind == kind}:
            bursts = [e for e in events if e.kind == kind and e.target == target]
            for burst in bursts:
                assert burst.end is not None and 0.5 <= burst.end - burst.time <= 1.0 + 1e-9
            for a, b in itertools.pairwise(bursts):
                assert a.end is not None and a.end <= b.time


def test_the_schedule_is_the_seeds_and_both_execution_modes_meet_it() -> None:
    """The same rUNSWift team, polling and strict, plays differently but meets the same
    disturbances at the same PLAYING times; another seed brings others."""

    def schedule(mode: str, seed: int) -> list[tuple[object, ...]]:
        disturbances = Disturbances(seed, OFTEN)
        play_match(
            RunswiftTeam(mode=mode, seed=seed), standing_team, rules=RULES, seed=seed,
            disturbances=disturbances,
        )  # fmt: skip
        return [_planned(e) for e in disturbances.events]

    polling = schedule("polling", 1)
    assert len({kind for kind, *_ in polling}) == len(KINDS)
    assert schedule("hierarchical", 1) == polling
    assert schedule("polling", 2) != polling


def _planned(event: Disturbance) -> tuple[object, ...]:
    """What the schedule fixes of an event (not whether play let it be applied)."""
    duration = None if event.end is None else round(event.end - event.time, 6)
    return event.kind, event.target, event.playing, event.direction, duration


def test_a_push_fells_a_standing_robot_and_one_lying_is_skipped() -> None:
    world = World(seed=0, rules=RULES)
    disturbances = Disturbances(0, only("push", 0.5), targets=("A2",))
    seen = 0
    for _ in playing(world, disturbances, 3.0):
        for event in disturbances.events[seen:]:
            if event.applied:
                assert world.robots["A2"].body.fallen is not None
                assert world.robots["A2"].body.fall_cause == "push"
            else:
                assert event.skipped == "lying"
        seen = len(disturbances.events)
    pushes = disturbances.events
    assert any(e.applied for e in pushes) and any(not e.applied for e in pushes)
    assert all(world.robots[n].body.fall_cause != "push" for n in ("A1", "A3", "B1", "B2"))


def test_a_kidnapped_robot_is_carried_to_a_legal_spot_and_its_localiser_is_not_told() -> None:
    team = RunswiftTeam(seed=0)
    disturbances = Disturbances(0, only("kidnap", 2.0), targets=("A3",))
    was: list[tuple[float, float]] = [(math.nan, math.nan)]
    just_moved: list[tuple[float, float, float, float]] = []
    believed: list[tuple[float, float]] = []  # (from the spot, from where it was), m

    def on_tick(world: World) -> None:
        body = world.robots["A3"].body
        for x, y, old_x, old_y in just_moved:  # a tick later: it has acted on its new frame
            pose = team.robots[3].pose()
            if pose.block != "lost":  # a lost localiser believes nothing in particular
                believed.append(
                    (math.hypot(pose.x - x, pose.y - y), math.hypot(pose.x - old_x, pose.y - old_y))
                )
        just_moved.clear()
        for event in disturbances.events[seen[0] :]:
            if event.applied:
                assert event.spot is not None
                x, y, theta = event.spot
                assert (body.x, body.y) == pytest.approx((x, y))
                assert math.remainder(body.theta - theta, 2 * math.pi) == pytest.approx(0.0)
                assert math.hypot(x - was[0][0], y - was[0][1]) >= KIDNAP_DISTANCE
                assert any("A3 moved by the referee" in what for _, what in world.log)
                just_moved.append((x, y, *was[0]))
        seen[0] = len(disturbances.events)
        was[0] = (body.x, body.y)

    seen = [0]
    play_match(team, standing_team, rules=RULES, seed=0, on_tick=on_tick,
               disturbances=disturbances)  # fmt: skip
    assert believed, "no kidnap was applied"
    for from_spot, from_before in believed:  # it believes it is where it was, not where it is
        assert from_before < from_spot


def test_kidnap_spots_are_on_the_field_outside_both_penalty_areas() -> None:
    rng = random.Random(0)
    field = DEFAULT_FIELD
    box_x = field.half_length - field.penalty_box_depth
    for _ in range(2000):
        x, y, theta = legal_spot(rng, field)
        assert abs(x) < field.half_length - 0.2 and abs(y) < field.half_width - 0.2
        assert abs(x) < box_x or abs(y) > field.penalty_box_width / 2
        assert -math.pi <= theta <= math.pi


def test_in_a_gamecontroller_blackout_the_robots_frames_carry_no_packets() -> None:
    world = World(seed=1, rules=RULES)
    rates = only("gc_blackout", 1.0, burst=(1.0, 1.5))
    disturbances = Disturbances(1, rates, targets=("A2",))
    during: list[int] = []
    others_during = outside = 0
    for frames in playing(world, disturbances, 5.0):
        if disturbances.active("gc_blackout", "A2", world.time):
            during.append(len(frames["A2"].game_packets))
            others_during += len(frames["A1"].game_packets)
        else:
            outside += len(frames["A2"].game_packets)
    assert during and not any(during)
    assert others_during >= 2  # 2 Hz: the GameController kept sending meanwhile
    assert outside >= 2


def test_in_a_dropout_the_robot_gets_no_images_and_optionally_no_foot_sensors() -> None:
    world = World(seed=2, rules=RULES)
    rates = only("dropout", 1.0, burst=(1.0, 1.5), dropout_feet=True)
    disturbances = Disturbances(2, rates, targets=("A1",))
    dropped = seen_meanwhile = images_after = 0
    for frames in playing(world, disturbances, 5.0):
        frame = frames["A1"]
        if disturbances.active("dropout", "A1", world.time):
            dropped += 1
            assert frame.sightings == () and not frame.camera_frame and frame.camera is None
            assert all(force == 0.0 for foot in frame.foot_sensors.values() for force in foot)
            seen_meanwhile += frames["A2"].camera_frame
        elif frame.camera_frame:
            images_after += 1
            assert any(force > 0.0 for foot in frame.foot_sensors.values() for force in foot)
    assert dropped >= 100 and seen_meanwhile >= 30 and images_after >= 30


class Chatter:
    """A robot that stands and tells its teammates the time on each tick it may; it keeps
    when it sent, and who sent what it heard when."""

    def __init__(self, team_number: int, player: int, log: dict[str, list[float]]) -> None:
        self.link: TeamLink | None = None
        self.team_number, self.player, self.log = team_number, player, log

    def connect(self, transport: Transport) -> None:
        self.link = TeamLink(self.team_number, self.player, transport)

    def act(self, frame: SensorFrame) -> JointCommand:
        assert self.link is not None
        self.log["heard"].extend(decode(packet).time for packet in frame.team_packets)
        sent = self.link.send(frame.time, Report(ball=None, pose=PoseReport(0.0, 0.0, 0.0)))
        if sent is not None:
            self.log["sent"].append(frame.time)
        return JointCommand(messages=() if sent is None else (sent,))


def test_in_a_team_blackout_every_message_the_team_sends_is_lost() -> None:
    log: dict[str, list[float]] = {"sent": [], "heard": []}
    disturbances = Disturbances(4, only("team_blackout", 1.0, burst=(1.0, 1.5)))
    ideal = DeliveryModel(latency=0.0, jitter=0.0, loss=0.0, seed=4)

    def chatter(team_number: int, attack: float, player: int) -> Chatter:
        return Chatter(team_number, player, log)

    result = play_match(chatter, standing_team, rules=RULES, seed=4, comms=ideal,
                        disturbances=disturbances)  # fmt: skip
    bursts = [e for e in disturbances.events if e.applied]
    assert bursts and all(e.target == "A" for e in bursts)

    def blacked_out(sent: float) -> bool:
        return any(e.time <= sent < e.end for e in bursts if e.end is not None)

    in_bursts = sum(map(blacked_out, log["sent"]))
    assert 0 < in_bursts < len(log["sent"])
    assert result.messages["A"]["lost"] == 2 * in_bursts  # to each of two teammates
    assert not any(map(blacked_out, log["heard"]))
    # all the rest is heard by both teammates (but what the last tick sent)
    through = 2 * (len(log["sent"]) - in_bursts)
    assert through - 2 * 3 <= len(log["heard"]) <= through


def test_the_teams_never_import_the_simulators_internals() -> None:
    """A controller learns of a disturbance only through its sensors: the team packages do
    not load the disturbances, the world or the referee."""
    code = (
        "import sys\n"
        "import taskhier.domains.soccer.runswift, taskhier.domains.soccer.teams\n"
        "print(' '.join(m for m in sys.modules if m.rsplit('.', 1)[-1] in "
        "('disturbances', 'world', 'referee', 'match')))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == []
