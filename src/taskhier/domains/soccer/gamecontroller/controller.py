"""The GameController: the state of play of an SPL match, advanced by a simulated clock.

States follow the SPL rules of 2010: INITIAL → READY (robots walk to their kick-off places)
→ SET (robots stand; referees may reposition) → PLAYING → … → FINISHED. A goal sends the
game back to READY with the kick-off to the team that conceded; a half ends on its clock;
a penalised robot sits out for a fixed time (30 s for leaving the field). Every change marks
the state as changed, so that a broadcaster can send a packet at once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from taskhier.domains.soccer.gamecontroller.protocol import (
    GameControlData,
    GameState,
    Penalty,
    RobotInfo,
    TeamInfo,
)


@dataclass(frozen=True)
class MatchRules:
    """Durations of a match, in seconds; READY and SET are timed as a referee would."""

    halves: int = 2
    half_seconds: float = 600.0
    players_per_team: int = 3
    ready_seconds: float = 45.0
    set_seconds: float = 5.0
    penalty_seconds: float = 30.0

    def __post_init__(self) -> None:
        if self.halves < 1 or self.half_seconds <= 0 or self.players_per_team < 1:
            raise ValueError("a match needs at least one half, a positive half and one player")
        if min(self.ready_seconds, self.set_seconds, self.penalty_seconds) < 0:
            raise ValueError("READY, SET and penalty durations cannot be negative")


@dataclass
class _Penalty:
    kind: Penalty
    until: float | None


@dataclass
class TeamState:
    """One team during the match."""

    number: int
    colour: int
    score: int = 0
    penalties: dict[int, _Penalty] = field(default_factory=dict)


class GameController:
    """Runs the state of play; call `update(now)` as simulated time passes.

    `teams` are the two team numbers; the first kicks off the first half. `version` picks the
    packet layout (7: the 2010 one, 18: the current one).
    """

    def __init__(
        self,
        teams: tuple[int, int],
        rules: MatchRules | None = None,
        *,
        version: int = 7,
    ) -> None:
        if teams[0] == teams[1]:
            raise ValueError(f"the two teams need different numbers, got {teams}")
        if version not in (7, 18):
            raise ValueError(f"packet version must be 7 or 18, got {version}")
        self.rules = rules or MatchRules()
        self.version = version
        self.teams = (TeamState(teams[0], colour=0), TeamState(teams[1], colour=1))
        self.state = GameState.INITIAL
        self.half = 1
        self.kicking_team = teams[0]
        self.secs_remaining = self.rules.half_seconds
        self.packet_number = 0
        self.changed = True
        self.events: list[tuple[float, str]] = []
        self._entered = 0.0
        self._clock: float | None = None

    # ----------------------------------------------------------------- transitions
    def _enter(self, state: GameState, now: float, why: str) -> None:
        self.state = state
        self._entered = now
        self.changed = True
        self.events.append((now, f"{state.name}: {why}"))

    def start(self, now: float) -> None:
        """Leave INITIAL: robots go to their kick-off positions."""
        if self.state is not GameState.INITIAL:
            raise ValueError(f"start() needs INITIAL, the game is in {self.state.name}")
        self._enter(GameState.READY, now, f"half {self.half}, kick-off {self.kicking_team}")

    def update(self, now: float) -> None:
        """Advance timers: READY → SET → PLAYING, the half clock, penalties running out."""
        last = self._clock if self._clock is not None else now
        self._clock = now
        if self.state is GameState.READY and now - self._entered >= self.rules.ready_seconds:
            self._enter(GameState.SET, now, "robots placed")
        elif self.state is GameState.SET and now - self._entered >= self.rules.set_seconds:
            self._enter(GameState.PLAYING, now, "kick-off")
        elif self.state is GameState.PLAYING:
            self.secs_remaining = max(0.0, self.secs_remaining - (now - last))
            if self.secs_remaining <= 0.0:
                self._end_half(now)
        for team in self.teams:
            for player, penalty in list(team.penalties.items()):
                if penalty.until is not None and now >= penalty.until:
                    self.unpenalise(team.number, player, now)

    def _end_half(self, now: float) -> None:
        for team in self.teams:
            team.penalties.clear()
        if self.half >= self.rules.halves:
            self._enter(GameState.FINISHED, now, "final whistle")
            return
        self.half += 1
        self.secs_remaining = self.rules.half_seconds
        self.kicking_team = self.teams[(self.half - 1) % 2].number
        self._enter(GameState.INITIAL, now, f"half-time, half {self.half} next")

    def goal(self, scorer: int, now: float) -> None:
        """A goal: the score changes, the game returns to READY, the other team kicks off."""
        if self.state is not GameState.PLAYING:
            raise ValueError(f"a goal can only count while PLAYING, not in {self.state.name}")
        team = self._team(scorer)
        team.score += 1
        self.kicking_team = self._other(scorer).number
        self._enter(GameState.READY, now, f"goal for {scorer} ({self.score_text()})")

    def penalise(
        self,
        team_number: int,
        player: int,
        kind: Penalty,
        now: float,
        seconds: float | None = None,
    ) -> None:
        """Remove a robot (1-based player number) for `seconds` (default: the rules' 30 s);
        a manual penalty lasts until `unpenalise`."""
        self._check_player(player)
        duration = self.rules.penalty_seconds if seconds is None else seconds
        until = None if kind is Penalty.MANUAL else now + duration
        self._team(team_number).penalties[player] = _Penalty(kind, until)
        self.changed = True
        self.events.append((now, f"penalty {kind.name} for {team_number}/{player}"))

    def unpenalise(self, team_number: int, player: int, now: float) -> None:
        """Let a penalised robot back on."""
        self._check_player(player)
        if self._team(team_number).penalties.pop(player, None) is not None:
            self.changed = True
            self.events.append((now, f"unpenalised {team_number}/{player}"))

    # ----------------------------------------------------------------- copies
    def snapshot(self) -> dict[str, Any]:
        """The whole state of play except the events log, as JSON-safe data (floats survive
        exactly), so that a copy in another process can follow this controller."""
        return {
            "state": int(self.state),
            "half": self.half,
            "kicking_team": self.kicking_team,
            "secs_remaining": self.secs_remaining,
            "packet_number": self.packet_number,
            "changed": self.changed,
            "entered": self._entered,
            "clock": self._clock,
            "teams": [
                {
                    "score": team.score,
                    "penalties": [[p, int(x.kind), x.until] for p, x in team.penalties.items()],
                }
                for team in self.teams
            ],
        }

    def restore(self, snapshot: Mapping[str, Any]) -> None:
        """Take the state of play from `snapshot` (see `snapshot`); the teams and rules are
        those this controller was made with."""
        self.state = GameState(snapshot["state"])
        self.half = snapshot["half"]
        self.kicking_team = snapshot["kicking_team"]
        self.secs_remaining = snapshot["secs_remaining"]
        self.packet_number = snapshot["packet_number"]
        self.changed = snapshot["changed"]
        self._entered = snapshot["entered"]
        self._clock = snapshot["clock"]
        for team, data in zip(self.teams, snapshot["teams"], strict=True):
            team.score = data["score"]
            team.penalties = {p: _Penalty(Penalty(k), until) for p, k, until in data["penalties"]}

    # ----------------------------------------------------------------- views
    def score_text(self) -> str:
        a, b = self.teams
        return f"{a.number} {a.score} : {b.score} {b.number}"

    def penalty_of(self, team_number: int, player: int) -> Penalty:
        found = self._team(team_number).penalties.get(player)
        return Penalty.NONE if found is None else found.kind

    def data(self, now: float, version: int | None = None) -> GameControlData:
        """The packet contents for this moment (each call numbers a new packet). The kick-off
        team is a team number in version 18 and a team colour in version 7."""
        self.packet_number = (self.packet_number + 1) % 256
        teams = tuple(self._team_info(t, now) for t in self.teams)
        chosen = version or self.version
        kicking = self.kicking_team if chosen == 18 else self._team(self.kicking_team).colour
        return GameControlData(
            version=chosen,
            state=int(self.state),
            teams=(teams[0], teams[1]),
            players_per_team=self.rules.players_per_team,
            first_half=self.half == 1,
            kicking_team=kicking,
            secs_remaining=round(self.secs_remaining),
            packet_number=self.packet_number,
        )

    def _team_info(self, team: TeamState, now: float) -> TeamInfo:
        players = []
        for player in range(1, self.rules.players_per_team + 1):
            penalty = team.penalties.get(player)
            if penalty is None:
                players.append(RobotInfo())
                continue
            left = 0 if penalty.until is None else max(0, round(penalty.until - now))
            players.append(RobotInfo(int(penalty.kind), left))
        return TeamInfo(team.number, colour=team.colour, score=team.score, players=tuple(players))

    def _team(self, number: int) -> TeamState:
        for team in self.teams:
            if team.number == number:
                return team
        raise ValueError(f"team {number} does not play in this match ({self.score_text()})")

    def _other(self, number: int) -> TeamState:
        return self.teams[1] if self.teams[0].number == number else self.teams[0]

    def _check_player(self, player: int) -> None:
        if not 1 <= player <= self.rules.players_per_team:
            raise ValueError(f"player numbers are 1..{self.rules.players_per_team}, got {player}")
