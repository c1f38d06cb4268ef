"""The GameController in its own process: it follows the in-process one exactly, broadcasts
real UDP, and its failures are reported at once."""

import io
import socket
import time
from collections.abc import Callable, Mapping

import pytest

from taskhier.domains.soccer.gamecontroller.broadcaster import PACKET_PERIOD, packet_due
from taskhier.domains.soccer.gamecontroller.controller import GameController, MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState, Penalty, encode
from taskhier.domains.soccer.match import run_match
from taskhier.domains.soccer.runtime.gamecontroller_process import (
    GameControllerError,
    RemoteGameController,
)
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame
from taskhier.domains.soccer.sim.world import World

RULES = MatchRules(half_seconds=2.0, ready_seconds=0.5, set_seconds=0.3, penalty_seconds=1.0)
TEAMS = (1, 2)


def script(gc: GameController | RemoteGameController, tick: int, now: float) -> None:
    """The referee's and the world's events, by tick (the same for both controllers)."""
    if tick in (0, 500):
        gc.start(now)
    elif tick == 100:
        gc.goal(1, now)
    elif tick == 200:
        gc.penalise(2, 3, Penalty.LEAVING_THE_FIELD, now)
        gc.penalise(1, 2, Penalty.MANUAL, now)
    elif tick == 250:
        gc.unpenalise(1, 2, now)
    elif tick == 300:
        gc.goal(2, now)
        gc.penalise(1, 1, Penalty.PUSHING, now, 0.5)


def view(gc: GameController | RemoteGameController) -> tuple[object, ...]:
    penalties = [gc.penalty_of(team, p) for team in TEAMS for p in (1, 2, 3)]
    scores = [team.score for team in gc.teams]
    return gc.state, gc.half, gc.kicking_team, gc.secs_remaining, scores, penalties


def test_the_process_follows_the_in_process_game_controller_and_broadcasts_its_packets() -> None:
    robot = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    robot.bind(("127.0.0.1", 0))
    robot.settimeout(1.0)
    local = GameController(TEAMS, RULES)
    with RemoteGameController(TEAMS, RULES) as remote:
        with pytest.raises(ValueError, match="teams and rules"):
            World(rules=MatchRules(), game_controller=remote)
        remote.set_targets([robot.getsockname()[1]])
        last_packet: float | None = None
        expected: list[bytes] = []
        tick = 0
        while local.state is not GameState.FINISHED:
            now = round(tick * 0.01, 9)
            for gc in (local, remote):
                script(gc, tick, now)
                gc.update(now)
            assert view(remote) == view(local), f"tick {tick}"
            if packet_due(last_packet, now, PACKET_PERIOD) or local.changed:
                last_packet, local.changed = now, False
                expected.append(encode(local.data(now)))
                assert remote.packets(now) == (expected[-1],)
            else:
                assert remote.packets(now) == ()
            tick += 1
        assert remote.events == local.events
        assert [text for _, text in remote.events][-1] == "FINISHED: final whistle"
        with pytest.raises(ValueError, match="only count while PLAYING"):
            remote.goal(1, now)
            remote.update(now)
        assert remote.stop()["sent"] == len(expected)
    assert [robot.recv(256) for _ in expected] == expected
    robot.close()
    assert not remote.process.is_alive()


def referee(packets: list[bytes]) -> Callable[..., dict[str, JointCommand]]:
    """A match's decide step that keeps the packets robot A1 got and, while PLAYING, puts
    the ball into B's goal and robot B2 off the field."""

    def decide(world: World, frames: Mapping[str, SensorFrame]) -> dict[str, JointCommand]:
        packets.extend(frames["A1"].game_packets)
        playing = world.gc.state is GameState.PLAYING
        if playing and world.score() == {"A": 0, "B": 0} and not world.ball.moving:
            world.ball.place(2.5, 0.2)
            world.ball.kick(0.0, 3.0)
        if playing and world.stats.penalties == 0:
            world.robots["B2"].body.place(0.0, -(world.field.half_width + 0.5), 0.0)
        return {}

    return decide


def test_a_world_with_the_process_plays_the_same_match_as_with_its_own_controller() -> None:
    alone, apart = io.StringIO(), io.StringIO()
    packets: tuple[list[bytes], list[bytes]] = ([], [])
    run_match(World(seed=3, rules=RULES), referee(packets[0]), record=alone)
    with RemoteGameController(TEAMS, RULES) as remote:
        world = World(seed=3, rules=RULES, game_controller=remote)
        run_match(world, referee(packets[1]), record=apart)
        final_whistle = 1  # in the last frames, which no controller reads
        assert remote.stop()["sent"] == len(packets[1]) + final_whistle
    log = alone.getvalue()
    assert "goal for 1" in log and "penalty LEAVING_THE_FIELD for 2/2" in log
    assert "B2 back on the field" in log and "FINISHED" in log
    assert apart.getvalue() == log
    assert packets[1] == packets[0]


def test_a_dead_game_controller_process_is_reported_at_once() -> None:
    with RemoteGameController(TEAMS, RULES, timeout=30.0) as remote:
        remote.update(0.01)
        remote.process.kill()
        remote.process.join()
        time.sleep(0.2)  # long enough for the socket to notice: sending would then block
        started = time.monotonic()
        with pytest.raises(GameControllerError, match=r"died \(exit code -9\) at simulated"):
            remote.update(0.02)
        assert time.monotonic() - started < 1.0


def test_a_stalled_game_controller_process_is_reported_after_the_timeout() -> None:
    with RemoteGameController(TEAMS, RULES, timeout=0.3, fault=(0.05, "stall")) as remote:
        remote.update(0.04)
        with pytest.raises(GameControllerError, match="did not answer for 0.3 s"):
            remote.update(0.05)
    assert not remote.process.is_alive()
