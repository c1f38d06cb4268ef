"""The simulated match: rules applied to real bodies and a real ball."""

import math

import pytest

from taskhier.domains.soccer.gamecontroller import GameState, GameStateReceiver, Penalty
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.nao.gait import Walk
from taskhier.domains.soccer.sim.interface import TICK, JointCommand
from taskhier.domains.soccer.sim.world import JERSEYS, World

RULES = MatchRules(half_seconds=60.0, ready_seconds=1.0, set_seconds=0.5)


def playing_world(seed: int = 0) -> World:
    world = World(seed=seed, rules=RULES)
    world.start()
    while world.gc.state is not GameState.PLAYING:
        world.step({})
    return world


def test_a_ball_into_the_goal_scores_and_the_other_team_kicks_off() -> None:
    world = playing_world()
    world.ball.place(2.5, 0.2)
    world.ball.kick(0.0, 3.0)
    for _ in range(100):
        world.step({})
    assert world.score() == {"A": 1, "B": 0}
    assert world.gc.state in (GameState.READY, GameState.SET)
    assert world.gc.kicking_team == world.team_numbers["B"]
    assert world.ball.position == pytest.approx(world.field.kickoff_spot())


def test_a_ball_out_over_the_touch_line_is_put_back_on_the_field() -> None:
    world = playing_world()
    world.ball.place(0.5, 1.9)
    world.ball.kick(math.pi / 2, 2.0)
    for _ in range(50):
        world.step({})
    assert world.stats.outs == 1
    assert world.field.inside_field(world.ball.x, world.ball.y)


def test_a_robot_leaving_the_field_sits_out_thirty_seconds() -> None:
    world = playing_world()
    robot = world.robots["B2"]
    robot.body.place(0.0, -(world.field.half_width + 0.5), 0.0)
    robot.pose = (robot.body.x, robot.body.y, 0.0)
    world.step({})
    assert robot.penalised and world.stats.penalties == 1
    assert world.gc.penalty_of(robot.team_number, 2) is Penalty.LEAVING_THE_FIELD
    for _ in range(2990):
        world.step({})
    assert robot.penalised
    for _ in range(20):
        world.step({})
    assert not robot.penalised
    assert world.field.inside_field(robot.body.x, robot.body.y + 0.01)


def test_robots_read_the_game_state_from_real_packets() -> None:
    world = World(seed=0, rules=RULES)
    receiver = GameStateReceiver(team_number=world.team_numbers["A"])
    world.start()
    for _ in range(200):
        for packet in world.step({})["A1"].game_packets:
            receiver.feed(packet, world.time)
    assert receiver.state is GameState.PLAYING
    assert receiver.accepted >= 4 and not receiver.rejected


def test_a_hard_collision_makes_robots_fall() -> None:
    world = playing_world()
    a, b = world.robots["A2"], world.robots["B2"]
    a.body.place(0.0, 0.0, 0.0)
    b.body.place(0.15, 0.0, math.pi)
    a.pose, b.pose = (0.0, 0.0, 0.0), (0.15, 0.0, math.pi)
    a.walking_velocity, b.walking_velocity = (0.13, 0.0), (-0.13, 0.0)
    world._collide_robots()
    assert a.body.fallen is not None and b.body.fallen is not None


def test_walking_into_a_standing_robot_does_not_fell_either() -> None:
    world = playing_world()
    a, b = world.robots["A2"], world.robots["B2"]
    a.body.place(0.0, 0.0, 0.0)
    b.body.place(0.15, 0.0, math.pi)
    a.pose, b.pose = (0.0, 0.0, 0.0), (0.15, 0.0, math.pi)
    a.walking_velocity = (0.13, 0.0)
    world._collide_robots()
    assert a.body.fallen is None and b.body.fallen is None


def test_the_pelvis_rock_of_two_robots_walking_on_the_spot_side_by_side_fells_neither() -> None:
    world = playing_world()
    a, b = world.robots["A2"], world.robots["B2"]
    for robot, y in ((a, 0.0), (b, 0.2)):
        robot.body.place(0.0, y, 0.0)
        robot.pose = (0.0, y, 0.0)
    walks = {"A2": Walk(), "B2": Walk()}
    for _ in range(19):  # B starts half a step earlier, so they rock towards each other
        world.step({"B2": JointCommand(walks["B2"].tick(TICK, 0.0, 0.0, 0.01))})
    for _ in range(600):
        world.step({name: JointCommand(w.tick(TICK, 0.0, 0.0, 0.01)) for name, w in walks.items()})
    assert a.body.fallen is None and b.body.fallen is None


def test_robots_standing_in_contact_do_not_keep_falling() -> None:
    world = playing_world()
    a, b = world.robots["A2"], world.robots["B2"]
    a.body.place(0.0, 0.0, 0.0)
    b.body.place(0.19, 0.0, math.pi)
    a.pose, b.pose = (0.0, 0.0, 0.0), (0.19, 0.0, math.pi)
    for _ in range(200):
        world.step({})
    assert a.body.fallen is None and b.body.fallen is None
    assert math.hypot(a.body.x - b.body.x, a.body.y - b.body.y) >= 0.199


def test_the_same_seed_gives_the_same_match() -> None:
    runs = []
    for _ in range(2):
        world = playing_world(seed=3)
        world.ball.kick(0.7, 1.5)
        for _ in range(300):
            frames = world.step({})
        runs.append((world.snapshot(), frames["A2"].sightings))
    assert runs[0] == runs[1]


def test_ends_and_colours_swap_at_half_time_and_the_handlers_carry_the_robots() -> None:
    rules = MatchRules(half_seconds=2.0, ready_seconds=1.0, set_seconds=0.5)
    world = World(seed=0, rules=rules)
    assert world.defends("A") == "A" and world.defends("B") == "B"
    a2 = world.robots["A2"]
    assert a2.body.x < 0 and a2.body.y == pytest.approx(-world.field.half_width)
    world.start()
    while world.gc.half == 1:
        world.step({})
    assert world.defends("A") == "B" and world.own_goal_sign("A") == 1.0
    assert a2.body.x > 0, "team A now starts in the +x half"
    world.ball.place(-2.5, 0.2)
    world.start()
    while world.gc.state is not GameState.PLAYING:
        world.step({})
    world.ball.place(-2.5, 0.2)
    world.ball.kick(math.pi, 3.0)
    for _ in range(100):
        world.step({})
    assert world.score() == {"A": 1, "B": 0}, "into the −x goal is now a goal for A"


def test_frames_carry_no_odometry_and_a_camera_switch_costs_an_image() -> None:
    world = playing_world()
    frames = world.step({})
    assert not hasattr(frames["A1"], "odometry")
    images = []
    for tick in range(30):
        command = {"A1": JointCommand(camera=1)} if tick == 0 else {}
        frame = world.step(command)["A1"]
        images.append(frame.camera)
    assert images.count(0) == 0, "after the switch only the bottom camera streams"
    assert images.count(1) == 8, "9 frames in 0.3 s, the first lost to the switch"


def test_the_benign_profile_looks_through_both_cameras_and_carries_robots_at_set() -> None:
    world = World(seed=0, rules=RULES, profile="benign")
    a2 = world.robots["A2"]
    world.start()
    while world.gc.state is not GameState.SET:
        world.step({})
    assert (a2.body.x, a2.body.y) == pytest.approx(world._kickoff_spot(a2)[:2])
    frames = [world.step({})["A1"] for _ in range(10)]
    assert any(f.camera_frame for f in frames) and all(f.camera is None for f in frames)
    with pytest.raises(ValueError, match="unknown world profile"):
        World(profile="gentle")


def test_the_referee_moves_only_illegally_placed_robots_at_set() -> None:
    world = World(seed=0, rules=RULES)
    world.start()
    a2, a3 = world.robots["A2"], world.robots["A3"]
    world._put(a2, -1.5, 0.5, 0.0)  # own half, outside the circle: legal
    world._put(a3, 1.0, 0.5, 0.0)  # in the opponent's half: not
    while world.gc.state is not GameState.SET:
        world.step({})
    assert (a2.body.x, a2.body.y) == pytest.approx((-1.5, 0.5), abs=0.02)
    assert a3.body.x < 0, "carried back into its own half"
    assert any("A3 placed by the referee" in what for _, what in world.log)


def test_a_field_player_in_its_own_penalty_area_is_an_illegal_defender() -> None:
    world = playing_world()
    b2 = world.robots["B2"]
    world._put(b2, 2.8, 0.0, math.pi)  # B defends +x: inside its own box
    world.step({})
    world.step({})
    assert b2.penalised
    assert world.gc.penalty_of(b2.team_number, 2) is Penalty.ILLEGAL_DEFENDER
    goalie = world.robots["B1"]
    world._put(goalie, 2.8, 0.3, math.pi)
    for _ in range(5):
        world.step({})
    assert not goalie.penalised, "the goalkeeper may be there"


def test_a_shot_straight_from_the_kick_off_does_not_count() -> None:
    world = playing_world()  # A kicks off
    assert world.gc.kicking_team == world.team_numbers["A"]
    world.last_touch = "A"  # A's kick-off robot touches the ball in the centre circle...
    world.step({})
    world.ball.place(2.6, 0.1)  # ...and it rolls on into B's goal, untouched
    world.ball.kick(0.0, 2.0)
    for _ in range(60):
        world.step({})
    assert world.score() == {"A": 0, "B": 0}
    assert world.gc.kicking_team == world.team_numbers["B"], "the defenders kick off"
    assert any("no goal for A" in what for _, what in world.log)


def test_walking_into_an_opponents_back_is_pushing() -> None:
    world = playing_world()
    pusher, victim = world.robots["A2"], world.robots["B2"]
    world._put(victim, 0.5, 0.8, 0.0)  # B2 faces away from A2...
    world._put(pusher, 0.32, 0.8, 0.0)  # ...which walks into its back
    pusher.walking_velocity = (0.12, 0.0)
    world.step({})
    assert pusher.penalised and not victim.penalised
    assert world.gc.penalty_of(pusher.team_number, 2) is Penalty.PUSHING
    assert any("A2 penalised" in what for _, what in world.log)


def test_robots_are_seen_by_their_jersey_and_no_robot_sees_itself() -> None:
    world = playing_world()
    watcher, ahead, behind = world.robots["A1"], world.robots["B2"], world.robots["A3"]
    for robot, x in ((watcher, 0.0), (ahead, 1.2), (behind, -1.2)):
        robot.body.place(x, 0.0, 0.0)
        robot.pose = (x, 0.0, 0.0)
    jerseys = {"blue", "red"}
    seen: list[str] = []
    for _ in range(30):
        frame = world.step({})["A1"]
        seen += [s.ident for s in frame.sightings if s.kind == "robot"]
    ahead_jersey = JERSEYS[world.gc.colours_of(ahead.team_number).team % 2]
    assert seen and set(seen) == {ahead_jersey} <= jerseys


def test_the_feet_the_ball_meets_move_with_the_body_at_their_own_speed() -> None:
    world = playing_world()
    robot = world.robots["A2"]
    walk = Walk()
    world._put(robot, 0.0, 0.0, 0.0)
    assert robot.feet == {}
    world.step({})
    assert [v[2:] for v in robot.feet.values()] == [(0.0, 0.0), (0.0, 0.0)]  # just put down
    moving = 0
    for _ in range(200):
        before = {leg: robot.body.foot_pose(leg) for leg in ("L", "R")}
        world.step({"A2": JointCommand(walk.tick(TICK, 0.05, 0.0, 0.0))})
        for leg, (fx, fy, vx, vy) in robot.feet.items():
            x, y, _ = robot.body.foot_pose(leg)  # type: ignore[arg-type]
            assert (fx, fy) == (x, y)
            assert (vx, vy) == ((x - before[leg][0]) / TICK, (y - before[leg][1]) / TICK)
            moving += math.hypot(vx, vy) > 0.05
    assert moving > 50, "the swing foot is faster than the body"


@pytest.mark.parametrize(
    ("dx", "dy", "touch"),
    [
        (0.2, 0.0, False),
        (0.0, -0.2, False),
        (0.15, 0.15, False),
        (0.14, 0.14, True),
        (0.199, 0.0, True),
    ],
)
def test_robots_touch_when_their_centres_are_closer_than_two_radii(
    dx: float, dy: float, touch: bool
) -> None:
    world = playing_world()
    a, b = world.robots["A2"], world.robots["B2"]
    a.body.place(0.0, 0.0, 0.0)
    b.body.place(dx, dy, math.pi)
    world._collide_robots()
    assert (("A2", "B2") in world._touching) is touch
    distance = math.hypot(b.body.x - a.body.x, b.body.y - a.body.y)
    assert distance == pytest.approx(max(math.hypot(dx, dy), 0.2))
