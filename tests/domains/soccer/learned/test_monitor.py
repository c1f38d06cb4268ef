from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.learned.env import SUCCESS_PROGRESS
from taskhier.domains.soccer.learned.monitor import KickMonitor
from taskhier.domains.soccer.match import TEAMS, play_match
from taskhier.domains.soccer.runswift import RunswiftTeam


def test_the_monitor_follows_the_strikers_sub_tasks_in_a_match() -> None:
    team = RunswiftTeam(seed=1)
    monitor = KickMonitor(team)
    rules = MatchRules(halves=1, half_seconds=40.0, ready_seconds=2.0, set_seconds=1.0)
    play_match(team, TEAMS["simple"], rules=rules, seed=1, on_tick=monitor)
    summary = monitor.summary()
    assert len(monitor._strikers) == 6  # two Striker instances per robot
    assert summary["kicks"] + summary["abandoned"] + len(monitor._open) >= 1
    for kick in monitor.kicks:
        assert kick.seconds > 0
        assert kick.success == (kick.progress >= SUCCESS_PROGRESS)
    assert summary["successes"] == sum(k.success for k in monitor.kicks)
