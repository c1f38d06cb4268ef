"""The rUNSWift modes' natural exits, in real simulated matches executed hierarchically
(strictly): the striker ends after its kick, when its ball is lost or a teammate is closer
by Algorithm 1's margin; the supporter when the ball comes close or is forgotten; the goalie
when the ball leaves its zone or after its clearing kick, and it steps to where a shot will
cross its line. Every such end makes the Role run Algorithm 1 again."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import pytest

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift.goalie import GOALIE_LINE, ROLLING_FRICTION
from taskhier.domains.soccer.runswift.hierarchy import build_hierarchy
from taskhier.domains.soccer.runswift.team import RunswiftRobot
from taskhier.domains.soccer.sim.field import DEFAULT_FIELD
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame
from taskhier.domains.soccer.sim.world import World
from taskhier.policies import ROLE_CONSTANTS

RULES = MatchRules(halves=1, half_seconds=30.0, ready_seconds=3.0, set_seconds=1.0)
ROLE = "GameController/Player{}/Role"


@dataclass
class Sample:
    """One robot in one tick: whether its Role decided, the role it holds, its ball tracker's
    block, and the states of the Role and its roles (None when not running)."""

    time: float
    playing: bool
    decided: bool
    role: str | None
    ball: str
    states: dict[str, Any]


@dataclass
class Log:
    robots: dict[int, RunswiftRobot] = field(default_factory=dict)
    samples: dict[int, list[Sample]] = field(default_factory=lambda: {1: [], 2: [], 3: []})
    ball: list[tuple[float, float, float]] = field(default_factory=list)


class Blindfolded(RunswiftRobot):
    """A rUNSWift robot that sees no ball while ``blind(time, player)``: a dropout of the
    ball detector."""

    def __init__(self, *args: Any, blind: Callable[[float, int], bool], **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.blind = blind

    def act(self, frame: SensorFrame) -> JointCommand:
        if self.blind(frame.time, frame.player):
            balls = tuple(s for s in frame.sightings if s.kind != "ball")
            frame = dataclasses.replace(frame, sightings=balls)
        return super().act(frame)


CHILDREN = ("Striker", "Supporter", "Goalie", "Goalie/Patrol", "Goalie/Striker")


def play(
    event: Callable[[World], None] | None = None,
    blind: Callable[[float, int], bool] = lambda t, p: False,
    rules: MatchRules = RULES,
    seed: int = 3,
) -> Log:
    """A strict match of the rUNSWift team against a standing one, sampled every tick."""
    log = Log()

    def make(number: int, attack: float, player: int) -> RunswiftRobot:
        robot = Blindfolded(number, attack, player, mode="hierarchical", seed=seed, blind=blind)
        log.robots[player] = robot
        return robot

    def on_tick(world: World) -> None:
        if event is not None:
            event(world)
        playing = world.gc.state is GameState.PLAYING
        log.ball.append((world.time, world.ball.x, world.ball.y))
        for p, robot in log.robots.items():
            engine = robot.engine
            role = engine.instance(ROLE.format(p))
            states = {"Role": role.state}
            for child in CHILDREN:
                inst = engine.instance(f"{ROLE.format(p)}/{child}")
                states[child] = inst.state if inst.active else None
            log.samples[p].append(
                Sample(
                    world.time,
                    playing,
                    role.active and role.decided == engine.tick_no,
                    role.memory.role,
                    robot.ball().block,
                    states,
                )
            )

    play_match(make, TEAMS["stand"], rules=rules, seed=seed, on_tick=on_tick)
    return log


@pytest.fixture(scope="module")
def undisturbed() -> Log:
    return play()


def test_strict_execution_re_runs_algorithm_1_through_the_roles_exits(undisturbed: Log) -> None:
    """Without any disturbance the Role decides again as its roles end: before the exits it
    decided once per robot at kick-off (3 per minute over three robots)."""
    decisions = sum(s.decided and s.playing for p in (2, 3) for s in undisturbed.samples[p])
    playing = sum(s.playing for s in undisturbed.samples[2]) * 0.01 / 60.0
    assert decisions / playing > 6.0, f"{decisions} decisions of the field players' Roles"


def test_a_striker_ends_after_its_kick_has_played_to_its_end(undisturbed: Log) -> None:
    """The kick's last tick is followed by the Role deciding again (a strict Role decides
    only when its role ends), after the kick's whole length (3.8 s at full power)."""
    ended = [
        (p, now)
        for p in (2, 3)
        for before, now in pairs(undisturbed, p)
        if phase(before, "Striker") == "kick" and phase(now, "Striker") != "kick"
    ]
    assert ended, "no striker finished a kick"
    assert all(now.decided for _, now in ended), "the Role ran Algorithm 1 when a kick ended"
    p, end = ended[0]
    began = next(
        s.time
        for s in undisturbed.samples[p]
        if s.time <= end.time and phase(s, "Striker") == "kick"
    )
    assert end.time - began > 3.5


def pairs(log: Log, player: int) -> list[tuple[Sample, Sample]]:
    """Each tick of a player with the next one."""
    samples = log.samples[player]
    return list(itertools.pairwise(samples))


def phase(sample: Sample, child: str) -> str | None:
    """The phase of a striker (the Role's, or the goalie's) in a sample, if it is active."""
    state = sample.states[child]
    return None if state is None else str(state.phase)


def test_a_striker_hands_over_when_its_teammate_is_closer_by_algorithm_1s_margin(
    undisturbed: Log,
) -> None:
    """Both field players start as strikers (a player without a role strikes); the one
    farther from the ball by more than T1 yields, through the Role's goal."""
    yields = [
        (before, now)
        for p in (2, 3)
        for before, now in pairs(undisturbed, p)
        if before.role == "striker" and now.role == "supporter" and now.playing
    ]
    assert yields, "no striker ever yielded"
    for before, now in yields:
        role = now.states["Role"]
        assert role.ball_dist > role.other_dist + ROLE_CONSTANTS["T1"]
        assert phase(before, "Striker") != "kick", "a kick once begun is finished"


def test_a_supporter_takes_over_when_the_ball_comes_close(blindfolded: Log) -> None:
    """Both players lose the ball; the first to see it again is nearer than the other's
    forgotten ball (infinitely far) and takes over at once."""
    takeovers = [
        now
        for p in (2, 3)
        for before, now in pairs(blindfolded, p)
        if before.role == "supporter" and now.role == "striker" and now.playing
    ]
    assert takeovers, "no supporter ever took over"
    for now in takeovers:
        role = now.states["Role"]
        assert role.ball_dist < role.other_dist + ROLE_CONSTANTS["T2"]


@pytest.fixture(scope="module")
def blindfolded() -> Log:
    """Both field players' ball detectors fail for 9 s from t = 14 s."""
    return play(blind=lambda t, p: p != 1 and 14.0 <= t < 23.0, seed=3)


def test_a_striker_ends_when_its_ball_is_lost_and_then_searches(blindfolded: Log) -> None:
    lost = [
        (p, now)
        for p in (2, 3)
        for before, now in pairs(blindfolded, p)
        if phase(before, "Striker") is not None and now.decided and 14.0 < now.time < 23.0
    ]
    assert lost, "no striker ended while the ball was unseen"
    p, now = lost[0]
    assert now.ball == "lost", "it ended when its tracker lost the ball"
    assert next(b.ball for b, n in pairs(blindfolded, p) if n is now) != "lost", "at once"
    after = [s for s in blindfolded.samples[p] if now.time < s.time < 23.0]
    assert any(s.states["Striker"] and s.states["Striker"].phase == "search" for s in after)


def test_a_supporter_ends_when_the_ball_is_forgotten(blindfolded: Log) -> None:
    forgotten = [
        (before, now)
        for p in (2, 3)
        for before, now in pairs(blindfolded, p)
        if before.states["Supporter"] is not None and now.decided and 14.0 < now.time < 23.0
    ]
    assert forgotten, "no supporter ended while the ball was unseen"
    for before, now in forgotten:
        assert math.isfinite(before.states["Role"].ball_dist), "it had the ball"
        assert now.states["Role"].ball_dist == math.inf, "forgotten: older than BALL_FORGOTTEN"


def test_a_strict_hierarchy_with_t2_above_t1_is_refused() -> None:
    with pytest.raises(ValueError, match="thresholds: expected T1 >= T2"):
        build_hierarchy(thresholds={"T1": 0.2, "T2": 0.5})


# --- the goalie ---------------------------------------------------------------------------

OWN_LINE = -DEFAULT_FIELD.half_length
SHOT_FROM = (0.0, 1.2)
SHOT_TO = (OWN_LINE + GOALIE_LINE, -0.45)


def goalie_events(world: World) -> None:
    """A shot at t = 10 s; the ball put in the goalie's zone at 16 s and taken out of it at
    19 s, each time in front of the goalie, where its camera finds it; put in the zone again,
    in front of the goalie, at 24 s."""
    t = round(world.time * 100)
    if t == 1000:
        dx, dy = SHOT_TO[0] - SHOT_FROM[0], SHOT_TO[1] - SHOT_FROM[1]
        length = math.hypot(dx, dy)
        speed = math.sqrt(2.0 * ROLLING_FRICTION * length) + 0.5
        world.ball.place(*SHOT_FROM)
        world.ball.vx, world.ball.vy = speed * dx / length, speed * dy / length
    elif t == 1600:
        world.ball.place(OWN_LINE + 1.0, 0.3)
    elif t == 1900:
        world.ball.place(OWN_LINE + 2.6, 0.3)
    elif t == 2400:
        world.ball.place(OWN_LINE + 0.7, 0.1)


@pytest.fixture(scope="module")
def goalie() -> Log:
    rules = MatchRules(halves=1, half_seconds=44.0, ready_seconds=3.0, set_seconds=1.0)
    return play(event=goalie_events, rules=rules, seed=3)


def test_the_goalie_steps_to_where_a_shot_will_cross_its_line(goalie: Log) -> None:
    """The ball rolls from the left of the penalty mark towards the right half of the goal:
    the goalie's target on its line follows the tracker's velocity to the crossing, to the
    right, while the ball itself is still on the left."""
    ball_y = dict(zip(range(len(goalie.ball)), (y for _, _, y in goalie.ball), strict=True))
    during = [
        (s, ball_y[i])
        for i, s in enumerate(goalie.samples[1])
        if 10.5 < s.time < 11.0 and s.states["Goalie"] is not None
    ]
    assert during
    stepping = [s for s, y in during if s.states["Goalie"].target[1] < -0.15 and y > 0.2]
    assert len(stepping) > len(during) // 2, "the goalie aimed at the shot's crossing"
    assert all(s.states["Goalie/Patrol"] is not None for s, _ in during), "a shot is blocked"


def test_the_goalie_goes_for_a_ball_in_its_zone_and_ends_when_it_leaves(goalie: Log) -> None:
    samples = goalie.samples[1]
    went = [s.time for s in samples if 16.0 < s.time < 19.0 and s.states["Goalie/Striker"]]
    assert went, "the goalie never went for the ball in its zone"
    ended = [s.time for s in samples if 19.0 <= s.time < 21.0 and s.decided]
    assert ended, "the goalie did not end when the ball left its zone"
    assert ended[0] < 20.5, "as soon as its tracker has the ball outside (the ball moved out "
    "of its bottom camera's view: the tracker gives the old one up first)"
    back = [s for s in samples if ended[0] < s.time < 21.0]
    assert back and all(s.states["Goalie/Striker"] is None for s in back)


def test_the_goalie_ends_after_its_clearing_kick(goalie: Log) -> None:
    kicked = [
        now
        for before, now in pairs(goalie, 1)
        if phase(before, "Goalie/Striker") == "kick" and phase(now, "Goalie/Striker") != "kick"
    ]
    assert kicked, "the goalie never finished a clearing kick"
    assert all(now.decided for now in kicked), "the goalie ended, and the Role chose again"
