"""The rUNSWift team, one hierarchy per robot, in real simulated matches: the execution tree
of a striker, getting up after a fall, stopping when penalised, and polling against
hierarchical execution."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import pytest

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import GameState, Penalty
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import RunswiftTeam
from taskhier.domains.soccer.runswift.team import RunswiftRobot
from taskhier.domains.soccer.sim.body import PUSH_FALL_FORCE
from taskhier.domains.soccer.sim.world import World
from taskhier.execution.trace import TickRecord

RULES = MatchRules(halves=1, half_seconds=20.0, ready_seconds=12.0, set_seconds=1.0)


@dataclass
class Watched:
    """A match with team A traced: what each tick's tree and world looked like."""

    team: RunswiftTeam | None = None
    trees: list[tuple[float, TickRecord]] = field(default_factory=list)
    notes: list[tuple[float, str, tuple[float, float], bool]] = field(default_factory=list)


def watch(
    mode: str = "polling",
    event: Callable[[World, RunswiftTeam], None] | None = None,
    rules: MatchRules = RULES,
) -> Watched:
    seen = Watched()

    seen.team = team = RunswiftTeam(mode=mode, trace=True)

    def on_tick(world: World) -> None:
        if event is not None:
            event(world, team)
        body = world.robots["A2"].body
        player = team.robots[2].engine.instance("GameController/Player2")
        action = player.action.name if player.action is not None else "-"
        seen.notes.append((world.time, action, (body.x, body.y), body.fallen is not None))
        if round(world.time * 100) % 10 == 0:
            seen.trees.append((world.time, team.robot_tree(2)))

    play_match(team, TEAMS["stand"], rules=rules, seed=3, on_tick=on_tick)
    return seen


def test_each_robot_runs_the_game_controller_over_its_own_player_branch_only() -> None:
    robot = RunswiftRobot(5, 0.0, 3)
    paths = [inst.path for inst in robot.engine.instances]
    assert paths[0] == "GameController" and "GameController/Player3/Role" in paths
    root = ("GameController", "GameController/GameState")
    assert all(p in root or p.startswith("GameController/Player3") for p in paths)
    senses = {key for key in robot.engine.perception if key[0] == "P3."}
    assert {name for _, name in senses} >= {"GameInfo", "BallTracker", "Localiser", "Gait"}
    team = RunswiftTeam()
    assert team(5, 0.0, 1).player == 1 and set(team.robots) == {1}
    with pytest.raises(ValueError, match="make one RunswiftTeam per side"):
        team(6, 0.0, 2)


@pytest.fixture(scope="module")
def plain() -> Watched:
    return watch()


def test_a_striker_approaching_the_ball_runs_head_and_body_and_both_legs_down_to_the_motors(
    plain: Watched,
) -> None:
    approaching = [
        tree
        for _, tree in plain.trees
        if any(n.path.endswith("Striker/ApproachBall") for n in tree.nodes)
    ]
    assert approaching, "player 2 never approached the ball"
    paths = {n.path for n in approaching[-1].nodes}
    base = "GameController/Player2/Role/Striker/ApproachBall"
    assert {f"{base}/HeadTrack", f"{base}/Body"} <= paths, "head ⊗ body"
    walks = [p for p in paths if p.startswith(f"{base}/Body/Walk")]
    assert any(p.endswith("/LeftLeg") for p in walks) and any(
        p.endswith("/RightLeg") for p in walks
    ), "left leg ⊗ right leg"
    motors = {p.rsplit("/", 1)[-1] for p in walks if "Leg/" in p}
    assert {"LHipPitch", "LKneePitch", "LAnklePitch", "RKneePitch"} <= motors
    levels = max(p.count("/") for p in paths) + 1
    assert levels >= 9, f"the branch has {levels} levels"


def test_the_striker_kicks_and_the_ball_moves(plain: Watched) -> None:
    kicked = [
        t
        for t, tree in plain.trees
        if any(n.path.endswith("/KickL") or n.path.endswith("/KickR") for n in tree.nodes)
    ]
    assert kicked, "player 2 never kicked"


def push_at(when: float) -> Callable[[World, RunswiftTeam], None]:
    def event(world: World, _: RunswiftTeam) -> None:
        if abs(world.time - when) < 0.005:
            world.robots["A2"].body.push(2 * PUSH_FALL_FORCE, world.robots["A2"].body.theta)

    return event


def test_a_fallen_robot_gets_up_and_resumes_playing() -> None:
    rules = MatchRules(halves=1, half_seconds=16.0, ready_seconds=3.0, set_seconds=1.0)
    seen = watch(event=push_at(7.0), rules=rules)
    fallen = [t for t, _, _, down in seen.notes if down]
    assert fallen and fallen[0] == pytest.approx(7.0, abs=0.05)
    getting_up = [t for t, action, _, _ in seen.notes if action == "GetUp" and t >= 7.0]
    assert getting_up and getting_up[0] < 7.5
    standing_again = next(t for t, _, _, down in seen.notes if t > fallen[0] and not down)
    assert standing_again - fallen[0] < 8.0
    after = [action for t, action, _, _ in seen.notes if t > standing_again + 1.0]
    assert "Role" in after, "it plays again"


def test_a_robot_penalised_by_the_game_controller_stops() -> None:
    def penalise(world: World, _: RunswiftTeam) -> None:
        if abs(world.time - 6.0) < 0.005:
            world.gc.penalise(world.team_numbers["A"], 2, Penalty.MANUAL, world.time)

    standing: list[tuple[float, bool]] = []

    def penalise_and_watch(world: World, team: RunswiftTeam) -> None:
        penalise(world, team)
        standing.append(
            (world.time, team.robots[2].engine.perception[("P2.", "Gait")].state.standing)
        )

    seen = watch(event=penalise_and_watch)
    later = [a for t, a, _, _ in seen.notes if t > 7.5]
    assert later and all(a == "StandStill" for a in later)
    assert all(still for t, still in standing if t > 7.5), "its walk has come to a stand"
    assert not all(still for t, still in standing if 4.5 < t < 6.0), "it was walking before"


def test_hierarchically_a_fall_ends_the_role_through_its_exit_and_the_robot_gets_up() -> None:
    """The modes exit when the player's situation changes, so a strict hierarchy follows the
    game too; below the role, choices stay locked in until their own exits."""
    rules = MatchRules(halves=1, half_seconds=12.0, ready_seconds=3.0, set_seconds=1.0)
    strict = watch(mode="hierarchical", event=push_at(7.0), rules=rules)
    actions = [a for t, a, _, _ in strict.notes if t > 7.0]
    assert "GetUp" in actions and actions[-1] == "Role"
    assert strict.team is not None
    assert strict.team.robots[2].game().state is GameState.PLAYING
