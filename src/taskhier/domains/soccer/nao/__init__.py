"""What runs on the robot below behaviour and that every team uses: the joints, leg
kinematics, the walk and its limits, keyframes (kicks, get-ups), odometry from its own legs,
fall detection, the camera choice, robots seen, which goal is ours, and the places the
handlers and the team agree on. The simulator imports the robot's facts from here."""

from taskhier.domains.soccer.nao.camera import choose_camera
from taskhier.domains.soccer.nao.colours import Ends, attacked_colour, defends_blue
from taskhier.domains.soccer.nao.fall import FallDetector
from taskhier.domains.soccer.nao.odometry import ODOMETRY_SCALE, Odometer
from taskhier.domains.soccer.nao.robots import SeenRobots

__all__ = [
    "ODOMETRY_SCALE",
    "Ends",
    "FallDetector",
    "Odometer",
    "SeenRobots",
    "attacked_colour",
    "choose_camera",
    "defends_blue",
]
