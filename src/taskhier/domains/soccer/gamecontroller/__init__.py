"""The RoboCup SPL GameController: the state of play, its packets (versions 7 and 18) over
UDP on loopback, and the robots' receiver."""

from taskhier.domains.soccer.gamecontroller.broadcaster import GameControllerBroadcaster
from taskhier.domains.soccer.gamecontroller.controller import GameController, MatchRules
from taskhier.domains.soccer.gamecontroller.protocol import (
    GAME_PORT,
    PACKET_SIZE,
    PLAYER_SLOTS,
    RETURN_PORT,
    RETURN_SIZE,
    GameControlData,
    GamePhase,
    GameState,
    Penalty,
    ProtocolError,
    ReturnData,
    ReturnMessage,
    RobotInfo,
    SetPlay,
    TeamColour,
    TeamInfo,
    decode,
    decode_return,
    encode,
    encode_return,
    packet_version,
)
from taskhier.domains.soccer.gamecontroller.receiver import (
    GameStateReceiver,
    UdpGameStateListener,
    send_return,
)

__all__ = [
    "GAME_PORT",
    "PACKET_SIZE",
    "PLAYER_SLOTS",
    "RETURN_PORT",
    "RETURN_SIZE",
    "GameControlData",
    "GameController",
    "GameControllerBroadcaster",
    "GamePhase",
    "GameState",
    "GameStateReceiver",
    "MatchRules",
    "Penalty",
    "ProtocolError",
    "ReturnData",
    "ReturnMessage",
    "RobotInfo",
    "SetPlay",
    "TeamColour",
    "TeamInfo",
    "UdpGameStateListener",
    "decode",
    "decode_return",
    "encode",
    "encode_return",
    "packet_version",
    "send_return",
]
