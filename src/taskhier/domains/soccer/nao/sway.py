"""The Nao's sway and grip as its walk is tuned to them: the step cycle, the upper body's
rocking over the feet, and how much of a planted foot's motion reaches the ground.

The walk (:mod:`~taskhier.domains.soccer.nao.gait`) times and sizes its side-to-side rock from
these numbers, and the simulated body (:mod:`~taskhier.domains.soccer.sim.body`) is built to
them: its centre of pressure follows the pelvis as a damped second-order system of natural
period :data:`SWAY_PERIOD` and damping :data:`SWAY_DAMPING`, and its feet give on average
:data:`SLIP` of the motion a perfectly planted foot would.
"""

from __future__ import annotations

import math
from typing import Final

#: The rUNSWift fast walk's step cycle: one support phase, s.
STEP_CYCLE: Final = 0.38
#: One full left–right rock of the upper body (two steps of the walk), s.
SWAY_PERIOD: Final = 2.0 * STEP_CYCLE
SWAY_OMEGA: Final = 2.0 * math.pi / SWAY_PERIOD
SWAY_DAMPING: Final = 0.4
#: The share of a planted foot's motion relative to the pelvis that moves the body (the rest
#: is the foot sliding); rUNSWift's odometry was about 0.9 of the commanded step for this
#: reason.
SLIP: Final = 0.9
