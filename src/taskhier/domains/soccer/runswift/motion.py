"""A rUNSWift robot's motion generators: one gait and one keyframe player, whoever invokes
them. They are its :class:`Motion`, read as the sensor ``motion``, so that switching from one
behaviour's walk to another's keeps the step going instead of restarting it.

The motion levels are modules of their own: the walk (level 7, :mod:`.walk`), the legs
(level 8, :mod:`.legs`) and the joint motors (level 9, :mod:`.motors`), plus the kick
(:mod:`.kick`) and the get-up (:mod:`.getup`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Final

from taskhier.domains.soccer.nao.gait import Walk, stand_pose
from taskhier.domains.soccer.nao.keyframes import MotionPlayer

#: The pose the kick and the get-up command when idle.
STAND_POSE: Final[Mapping[str, float]] = stand_pose()


@dataclass
class Motion:
    """A robot's motion generators: the walk's gait and the keyframe player."""

    gait: Walk = field(default_factory=Walk)
    player: MotionPlayer = field(default_factory=MotionPlayer)

    def reset(self) -> None:
        """After a fall or a placement: the gait's phase means nothing any more."""
        self.gait.reset()
        self.player.stop()
