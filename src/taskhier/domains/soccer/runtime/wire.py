"""Sensor frames, joint commands and beliefs as bytes, exactly (floats survive the round
trip)."""

from __future__ import annotations

import json
from typing import Any

from taskhier.domains.soccer.record import Belief
from taskhier.domains.soccer.sim.interface import JointCommand, SensorFrame
from taskhier.domains.soccer.sim.vision import Sighting


def frame_to_bytes(frame: SensorFrame) -> bytes:
    data: dict[str, Any] = {
        "time": frame.time,
        "name": frame.name,
        "team_number": frame.team_number,
        "player": frame.player,
        "joints": dict(frame.joints),
        "foot_sensors": {k: list(v) for k, v in frame.foot_sensors.items()},
        "imu": list(frame.imu),
        "sightings": [[s.kind, s.ident, s.distance, s.bearing, s.side] for s in frame.sightings],
        "game_packets": [p.hex() for p in frame.game_packets],
        "camera_frame": frame.camera_frame,
        "camera": frame.camera,
        "team_packets": [p.hex() for p in frame.team_packets],
    }
    return json.dumps(data, separators=(",", ":")).encode()


def frame_from_bytes(raw: bytes) -> SensorFrame:
    data = json.loads(raw)
    return SensorFrame(
        time=data["time"],
        name=data["name"],
        team_number=data["team_number"],
        player=data["player"],
        joints=data["joints"],
        foot_sensors={k: (v[0], v[1], v[2], v[3]) for k, v in data["foot_sensors"].items()},
        imu=tuple(data["imu"]),
        sightings=tuple(Sighting(k, i, d, b, side) for k, i, d, b, side in data["sightings"]),
        game_packets=tuple(bytes.fromhex(p) for p in data["game_packets"]),
        camera_frame=data["camera_frame"],
        camera=data["camera"],
        team_packets=tuple(bytes.fromhex(p) for p in data["team_packets"]),
    )


def command_to_bytes(command: JointCommand) -> bytes:
    data = {
        "targets": dict(command.targets),
        "camera": command.camera,
        "messages": [m.hex() for m in command.messages],
    }
    return json.dumps(data, separators=(",", ":")).encode()


def command_from_bytes(raw: bytes) -> JointCommand:
    data = json.loads(raw)
    camera = data["camera"]
    targets = {str(k): float(v) for k, v in data["targets"].items()}
    messages = tuple(bytes.fromhex(m) for m in data["messages"])
    return JointCommand(targets, None if camera is None else int(camera), messages)


def belief_to_bytes(belief: Belief) -> bytes:
    """A robot's belief (`record.belief_of`), sent beside its command for the record."""
    ball = None if belief.ball is None else list(belief.ball)
    data = [belief.x, belief.y, belief.theta, belief.localiser, ball]
    return json.dumps(data, separators=(",", ":")).encode()


def belief_from_bytes(raw: bytes) -> Belief:
    x, y, theta, localiser, ball = json.loads(raw)
    seen = None if ball is None else (float(ball[0]), float(ball[1]))
    return Belief(float(x), float(y), float(theta), str(localiser), seen)
