"""A match across processes: the simulator, the GameController and one per robot controller.

The simulator is the server. Each tick it drives the GameController process (see
`gamecontroller_process`), which broadcasts its packets over UDP to every robot process,
then it sends every robot process its sensor frame over pyzmq and waits for the joint
command. In lockstep a robot's controller gets the packets its frame carries: the bytes the
GameController reports having broadcast, so the same seed gives the same match log as the
in-process runtime. The robot still drains its UDP socket and counts what arrived. In real
time the controller gets what its UDP socket received instead. Robots send "alive" return
packets once a second.

Team messages go the same way (the lockstep rule, docs/runswift.md): each robot process has
a team radio (`comms.UdpRadio`, a port of its own, its teammates' ports sent before the first
frame) that its controller sends on; it returns the bytes it sent with its joint command, the
match loop passes them through its team networks, and in lockstep the controller reads what
its frames carry while the radio is drained and counted; in real time it reads the radio.

A robot process that dies or does not answer within `stall_timeout` seconds is declared
failed: its robot goes limp on the field, the match goes on, and the failure is reported. If
the GameController process fails, the match cannot go on and `GameControllerError` says so.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import multiprocessing
import socket
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import zmq

from taskhier.domains.soccer.comms import DeliveryModel, UdpRadio
from taskhier.domains.soccer.gamecontroller.controller import MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import ReturnData, ReturnMessage
from taskhier.domains.soccer.gamecontroller.receiver import send_return
from taskhier.domains.soccer.match import TEAMS, MatchResult, Talker, TeamFactory, run_match
from taskhier.domains.soccer.record import DEFAULT_RATE, Belief, Sink, belief_of
from taskhier.domains.soccer.runtime.child import (
    connect_to_parent,
    inject,
    interrupts_left_to_parent,
    receive,
)
from taskhier.domains.soccer.runtime.gamecontroller_process import (
    LOOPBACK,
    RemoteGameController,
)
from taskhier.domains.soccer.runtime.sending import whole_messages
from taskhier.domains.soccer.runtime.wire import (
    belief_from_bytes,
    belief_to_bytes,
    command_from_bytes,
    command_to_bytes,
    frame_from_bytes,
    frame_to_bytes,
)
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame
from taskhier.domains.soccer.sim.world import World

STOP = b"stop"
HELLO = b"hello"
BYE = b"bye"
PEERS = b"peers"
#: The key of `faults` that injects a failure into the GameController process.
GAMECONTROLLER = "gamecontroller"
TEAM_NUMBERS = (1, 2)
#: How long (s) the simulator waits for the robots' final reports at the end.
REPORT_TIMEOUT = 2.0
#: What a robot process reports at the end (counts).
REPORTED = ("udp_received", "team_received", "team_carried")


@dataclass(frozen=True)
class Failure:
    """A robot process that stopped answering."""

    robot: str
    time: float
    reason: str


@dataclass(frozen=True)
class ProcessMatchResult:
    """The match, the robot processes that failed during it, and what crossed UDP: the
    packets the GameController process broadcast, those each robot process received, the
    robots whose return packets reached the GameController, and per robot the team messages
    its radio delivered (``team_received``) and those its frames carried (``team_carried``,
    what its controller read in lockstep)."""

    match: MatchResult
    failures: list[Failure] = field(default_factory=list)
    packets_broadcast: int = 0
    packets_received: dict[str, int] = field(default_factory=dict)
    alive: tuple[str, ...] = ()
    team_received: dict[str, int] = field(default_factory=dict)
    team_carried: dict[str, int] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        data = self.match.to_json()
        data["failures"] = [[f.robot, round(f.time, 2), f.reason] for f in self.failures]
        data["gamecontroller"] = {
            "packets_broadcast": self.packets_broadcast,
            "packets_received": dict(sorted(self.packets_received.items())),
            "alive": list(self.alive),
        }
        data["team_radio"] = {
            "received": dict(sorted(self.team_received.items())),
            "carried": dict(sorted(self.team_carried.items())),
        }
        return data


def udp_rows(result: ProcessMatchResult) -> list[tuple[str, str]]:
    """Table rows (label, value) saying what crossed UDP, for the command line."""
    received = ", ".join(f"{n} {c}" for n, c in sorted(result.packets_received.items()))
    team = ", ".join(f"{n} {c}" for n, c in sorted(result.team_received.items()) if c)
    return [
        ("GameController packets broadcast", str(result.packets_broadcast)),
        ("packets received over UDP", received or "none"),
        ("robots heard alive", ", ".join(result.alive) or "none"),
        ("team messages received over UDP", team or "none"),
    ]


def _drain(radio: socket.socket) -> tuple[bytes, ...]:
    """Every datagram waiting on the non-blocking socket."""
    packets = []
    while True:
        try:
            packets.append(radio.recv(2048))
        except OSError:  # nothing more waiting, or an ICMP error: UDP may lose packets
            return tuple(packets)


def robot_process(
    endpoint: str,
    name: str,
    team: TeamFactory,
    team_number: int,
    attack: float,
    player: int,
    fault: tuple[float, str] | None,
    return_address: tuple[str, int],
    realtime: bool,
    comms: DeliveryModel,
) -> None:
    """A robot's controller process: answer each sensor frame with a joint command.

    It listens for GameController packets on a UDP port of its own and for team messages on
    another (its team radio, of model `comms`; both ports announced in its hello, its
    teammates' ports received before the first frame), and sends "alive" to
    `return_address` once a simulated second. With `realtime` the controller gets the
    packets and messages its sockets received, else those its frame carries.
    `fault`: see `child.inject`."""
    context = zmq.Context()
    sock = connect_to_parent(context, zmq.DEALER, endpoint, identity=name.encode())
    radio = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    radio.bind((LOOPBACK, 0))
    radio.setblocking(False)
    team_radio = UdpRadio(team_number, player, comms)
    controller = team(team_number, attack, player)
    if isinstance(controller, Talker):
        controller.connect(team_radio)
    alive = ReturnData(version=1, team=team_number, player=player, message=ReturnMessage.ALIVE)
    received = carried = 0
    last_alive = -1
    ports = [radio.getsockname()[1], team_radio.address[1]]
    sock.send_multipart([HELLO, json.dumps(ports).encode()])
    while (message := receive(sock)) is not None and message[0] != STOP:
        if message[0] == PEERS:
            team_radio.peers = {int(p): port for p, port in json.loads(message[1]).items()}
            continue
        frame = frame_from_bytes(message[0])
        inject(fault, frame.time)
        packets = _drain(radio)
        received += len(packets)
        messages = team_radio.receive(frame.time)
        carried += len(frame.team_packets)
        if realtime:
            frame = dataclasses.replace(frame, game_packets=packets, team_packets=messages)
        if int(frame.time) != last_alive:
            last_alive = int(frame.time)
            with contextlib.suppress(OSError):  # UDP is best effort, as on a real field
                send_return(alive, *return_address, sock=radio)
        command = command_to_bytes(controller.act(frame))
        belief = belief_of(controller)
        sock.send_multipart([command] if belief is None else [command, belief_to_bytes(belief)])
    if message is not None:
        received += len(_drain(radio))
        report = {
            "udp_received": received,
            "team_received": team_radio.counts["read"],
            "team_carried": carried,
        }
        sock.send_multipart([BYE, json.dumps(report).encode()])
    team_radio.close()
    radio.close()
    sock.close()
    context.term()


def _final_reports(router: zmq.Socket[bytes], live: set[str]) -> dict[str, dict[str, int]]:
    """Stop the robot processes still playing; what each received over UDP."""
    with whole_messages():
        for name in sorted(live):
            router.send_multipart([name.encode(), STOP])
    received: dict[str, dict[str, int]] = {}
    deadline = time.monotonic() + REPORT_TIMEOUT
    while len(received) < len(live) and (left := deadline - time.monotonic()) > 0:
        if router.poll(max(1, int(left * 1000))):
            ident, *parts = router.recv_multipart()
            name = ident.decode()
            if name in live and len(parts) == 2 and parts[0] == BYE:
                report = json.loads(parts[1])
                received[name] = {key: int(report[key]) for key in REPORTED}
    return received


def play_match_processes(
    team_a: str | TeamFactory,
    team_b: str | TeamFactory,
    *,
    rules: MatchRules | None = None,
    seed: int = 0,
    record: Sink | None = None,
    realtime: bool = False,
    stall_timeout: float = 2.0,
    startup_timeout: float = 60.0,
    gamecontroller_timeout: float = 5.0,
    faults: Mapping[str, tuple[float, str]] | None = None,
    profile: str = "realistic",
    comms: DeliveryModel | None = None,
    record_rate: float = DEFAULT_RATE,
    teams: Mapping[str, str] | None = None,
) -> ProcessMatchResult:
    """Play a match with a GameController process and six robot processes (teams by name,
    see `match.TEAMS`, or as team factories that pickle, e.g. a ``RunswiftTeam`` with
    options) in the world ``profile`` (see `sim.profile`), the team wireless of model
    ``comms`` (default: as `match.play_match`).

    In lockstep (the default) the world waits for every answer; with `realtime` each tick
    also waits for its wall-clock time, so a match lasts as long as a real one. `faults`
    maps robot names, or `GAMECONTROLLER`, to (simulated time, "die" | "stall") for fault
    injection. ``record`` receives the match record at ``record_rate``, naming the
    ``teams``, with the beliefs each robot process reports beside its command (what its
    controller's perception modules hold after its tick, `record.belief_of`).
    Raises `GameControllerError` if the GameController process dies or does not answer for
    `gamecontroller_timeout` seconds."""
    factory_a, factory_b = (_factory(team_a), _factory(team_b))
    faults = faults or {}
    rules = rules or MatchRules()
    model = comms if comms is not None else DeliveryModel(seed=seed)
    context = zmq.Context()
    router = context.socket(zmq.ROUTER)
    router.setsockopt(zmq.LINGER, 0)
    port = router.bind_to_random_port(f"tcp://{LOOPBACK}")
    endpoint = f"tcp://{LOOPBACK}:{port}"
    spawn = multiprocessing.get_context("spawn")
    processes: dict[str, Any] = {}
    failures: list[Failure] = []
    live: set[str] = set()
    gc: RemoteGameController | None = None
    try:
        gc = RemoteGameController(
            TEAM_NUMBERS,
            rules,
            timeout=gamecontroller_timeout,
            startup_timeout=startup_timeout,
            fault=faults.get(GAMECONTROLLER),
            context=context,
        )
        world = World(
            seed=seed, rules=rules, team_numbers=TEAM_NUMBERS, game_controller=gc, profile=profile
        )
        for robot in world.robots.values():
            team, attack = (factory_a, 0.0) if robot.team == "A" else (factory_b, math.pi)
            args = (
                endpoint,
                robot.name,
                team,
                robot.team_number,
                attack,
                robot.player,
                faults.get(robot.name),
                gc.return_address,
                realtime,
                model,
            )
            process = spawn.Process(target=robot_process, args=args, daemon=True)
            with interrupts_left_to_parent():
                process.start()
            processes[robot.name] = process
        poller = zmq.Poller()
        poller.register(router, zmq.POLLIN)
        ports: dict[str, list[int]] = {}
        deadline = time.monotonic() + startup_timeout
        while len(live) < len(processes) and time.monotonic() < deadline:
            if poller.poll(100):
                ident, *parts = router.recv_multipart()
                if len(parts) == 2 and parts[0] == HELLO:
                    live.add(ident.decode())
                    ports[ident.decode()] = [int(port) for port in json.loads(parts[1])]
        for name in sorted(set(processes) - live):
            failures.append(Failure(name, 0.0, "did not start"))
            world.go_limp(name, "its process did not start")
        gc.set_targets([ports[name][0] for name in sorted(live)])
        _introduce_teammates(router, world, live, {name: p[1] for name, p in ports.items()})

        started = time.monotonic()
        #: What each robot's perception held after its last tick, as it reported it.
        beliefs: dict[str, Belief] = {}

        def decide(world: World, frames: Mapping[str, SensorFrame]) -> dict[str, JointCommand]:
            if realtime:
                time.sleep(max(0.0, started + world.time - time.monotonic()))
            with whole_messages():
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
                ident, *parts = router.recv_multipart()
                name = ident.decode()
                if name in live and 1 <= len(parts) <= 2:
                    commands[name] = command_from_bytes(parts[0])
                    if len(parts) == 2:
                        beliefs[name] = belief_from_bytes(parts[1])
            for name in sorted(live - set(commands)):
                reason = "died" if not processes[name].is_alive() else "stalled"
                failures.append(Failure(name, world.time, reason))
                world.go_limp(name, f"its process {reason}")
                live.discard(name)
                processes[name].terminate()
            return commands

        result = run_match(
            world,
            decide,
            record=record,
            comms=model,
            record_rate=record_rate,
            beliefs=lambda: {name: beliefs[name] for name in sorted(beliefs) if name in live},
            teams=teams,
        )
        stats = gc.stop()
    finally:
        received = _final_reports(router, live)
        if gc is not None:
            gc.close()
        for name, process in processes.items():
            if name in live:
                process.join(timeout=REPORT_TIMEOUT)
            if process.is_alive():
                process.terminate()
            process.join()
        router.close()
        context.term()
    names = {(r.team_number, r.player): r.name for r in world.robots.values()}
    return ProcessMatchResult(
        result,
        failures,
        packets_broadcast=stats["sent"],
        packets_received={name: r["udp_received"] for name, r in received.items()},
        alive=tuple(names[t, p] for t, p in stats["alive"] if (t, p) in names),
        team_received={name: r["team_received"] for name, r in received.items()},
        team_carried={name: r["team_carried"] for name, r in received.items()},
    )


def _introduce_teammates(
    router: zmq.Socket[bytes], world: World, live: set[str], ports: Mapping[str, int]
) -> None:
    """Send each live robot process its live teammates' team-radio ports (player → port)."""
    with whole_messages():
        for name in sorted(live):
            robot = world.robots[name]
            peers = {
                other.player: ports[other.name]
                for other in world.robots.values()
                if other.team == robot.team and other.name != name and other.name in live
            }
            router.send_multipart([name.encode(), PEERS, json.dumps(peers).encode()])


def _factory(team: str | TeamFactory) -> TeamFactory:
    """A team by name (see `match.TEAMS`), or a team factory itself, which must pickle: each
    robot process gets its own copy (e.g. ``RunswiftTeam(mode="hierarchical")``)."""
    if not isinstance(team, str):
        return team
    if team not in TEAMS:
        raise ValueError(f"unknown team {team!r} (known: {', '.join(sorted(TEAMS))})")
    return TEAMS[team]
