"""A match with every robot controller in its own process, in lockstep over pyzmq.

The simulator is the server: each tick it sends every robot process its sensor frame and
waits for the joint command. A robot process that dies or does not answer within
`stall_timeout` seconds is declared failed: its robot goes limp on the field, the match goes
on, and the failure is reported. With the same seed the match log is identical to the
in-process runtime's, since the frames and commands cross the wire exactly.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import IO, Any

import zmq

from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.match import TEAMS, MatchResult, run_match
from taskhier.domains.soccer.runtime.wire import (
    command_from_bytes,
    command_to_bytes,
    frame_from_bytes,
    frame_to_bytes,
)
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame
from taskhier.domains.soccer.sim.world import World

STOP = b"stop"
HELLO = b"hello"


@dataclass(frozen=True)
class Failure:
    """A robot process that stopped answering."""

    robot: str
    time: float
    reason: str


@dataclass(frozen=True)
class ProcessMatchResult:
    """The match, and the robot processes that failed during it."""

    match: MatchResult
    failures: list[Failure] = field(default_factory=list)


def robot_process(
    endpoint: str,
    name: str,
    team: str,
    team_number: int,
    attack: float,
    player: int,
    fault: tuple[float, str] | None,
) -> None:
    """A robot's controller process: answer each sensor frame with a joint command.

    `fault` is an injected failure: at that simulated time the process exits abruptly
    ("die") or stops answering ("stall")."""
    context = zmq.Context()
    sock = context.socket(zmq.DEALER)
    sock.setsockopt(zmq.IDENTITY, name.encode())
    sock.setsockopt(zmq.LINGER, 0)
    sock.connect(endpoint)
    controller = TEAMS[team](team_number, attack, player)
    sock.send(HELLO)
    while True:
        message = sock.recv()
        if message == STOP:
            break
        frame = frame_from_bytes(message)
        if fault is not None and frame.time >= fault[0]:
            if fault[1] == "die":
                os._exit(3)
            time.sleep(3600)
        sock.send(command_to_bytes(controller.act(frame)))
    sock.close()
    context.term()


def play_match_processes(
    team_a: str,
    team_b: str,
    *,
    rules: MatchRules | None = None,
    seed: int = 0,
    record: IO[str] | None = None,
    realtime: bool = False,
    stall_timeout: float = 2.0,
    startup_timeout: float = 60.0,
    faults: Mapping[str, tuple[float, str]] | None = None,
) -> ProcessMatchResult:
    """Play a match with six robot processes (teams by name, see `match.TEAMS`).

    In lockstep (the default) the world waits for every answer; with `realtime` each tick
    also waits for its wall-clock time, so a match lasts as long as a real one. `faults`
    maps robot names to (simulated time, "die" | "stall") for fault injection."""
    for team in (team_a, team_b):
        if team not in TEAMS:
            raise ValueError(f"unknown team {team!r} (known: {', '.join(sorted(TEAMS))})")
    world = World(seed=seed, rules=rules)
    context = zmq.Context()
    router = context.socket(zmq.ROUTER)
    router.setsockopt(zmq.LINGER, 0)
    port = router.bind_to_random_port("tcp://127.0.0.1")
    endpoint = f"tcp://127.0.0.1:{port}"
    spawn = multiprocessing.get_context("spawn")
    processes: dict[str, Any] = {}
    for robot in world.robots.values():
        team, attack = (team_a, 0.0) if robot.team == "A" else (team_b, math.pi)
        args = (
            endpoint,
            robot.name,
            team,
            robot.team_number,
            attack,
            robot.player,
            (faults or {}).get(robot.name),
        )
        processes[robot.name] = spawn.Process(target=robot_process, args=args, daemon=True)
    for process in processes.values():
        process.start()
    poller = zmq.Poller()
    poller.register(router, zmq.POLLIN)
    failures: list[Failure] = []
    live: set[str] = set()
    try:
        deadline = time.monotonic() + startup_timeout
        while len(live) < len(processes) and time.monotonic() < deadline:
            if poller.poll(100):
                ident, message = router.recv_multipart()
                if message == HELLO:
                    live.add(ident.decode())
        for name in sorted(set(processes) - live):
            failures.append(Failure(name, 0.0, "did not start"))
            world.go_limp(name, "its process did not start")

        started = time.monotonic()

        def decide(world: World, frames: Mapping[str, SensorFrame]) -> dict[str, JointCommand]:
            if realtime:
                time.sleep(max(0.0, started + world.time - time.monotonic()))
            for name in sorted(live):
                router.send_multipart([name.encode(), frame_to_bytes(frames[name])])
            commands: dict[str, JointCommand] = {}
            until = time.monotonic() + stall_timeout
            while len(commands) < len(live):
                left = until - time.monotonic()
                if left <= 0 or not poller.poll(max(1, int(left * 1000))):
                    if time.monotonic() >= until:
                        break
                    continue
                ident, message = router.recv_multipart()
                name = ident.decode()
                if name in live:
                    commands[name] = command_from_bytes(message)
            for name in sorted(live - set(commands)):
                reason = "died" if not processes[name].is_alive() else "stalled"
                failures.append(Failure(name, world.time, reason))
                world.go_limp(name, f"its process {reason}")
                live.discard(name)
                processes[name].terminate()
            return commands

        result = run_match(world, decide, record=record)
    finally:
        for name in live:
            router.send_multipart([name.encode(), STOP])
        for process in processes.values():
            process.join(timeout=5)
            if process.is_alive():
                process.terminate()
        router.close()
        context.term()
    return ProcessMatchResult(result, failures)
