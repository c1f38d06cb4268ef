"""A top-down picture of one moment of the match, written to PNG with matplotlib."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Circle, Rectangle

from taskhier.domains.soccer.sim.world import ROBOT_RADIUS, World

COLOURS = {"A": "#1f5fbf", "B": "#c0392b"}


def render(world: World, path: str | Path, *, title: str | None = None) -> Path:
    """Field lines, goals, the ball, and each robot with its heading, camera direction,
    penalty and fall state."""
    f = world.field
    figure, axes = plt.subplots(figsize=(8.0, 5.6))
    axes.add_patch(
        Rectangle(
            (-f.carpet_half_length, -f.carpet_half_width),
            2 * f.carpet_half_length,
            2 * f.carpet_half_width,
            color="#3c8d3c",
        )
    )
    line: dict[str, Any] = {"fill": False, "edgecolor": "white", "linewidth": 2}
    axes.add_patch(
        Rectangle((-f.half_length, -f.half_width), 2 * f.half_length, 2 * f.half_width, **line)
    )
    axes.plot([0, 0], [-f.half_width, f.half_width], color="white", linewidth=2)
    axes.add_patch(Circle((0, 0), f.centre_circle_radius, **line))
    for side, sign in (("A", -1), ("B", 1)):
        xmin, xmax, ymin, ymax = f.penalty_box(side)
        axes.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, **line))
        back = f.goal_back_x(side)
        goal_x = f.goal_line_x(side)
        axes.add_patch(
            Rectangle(
                (min(goal_x, back), -f.goal_width / 2),
                abs(back - goal_x),
                f.goal_width,
                color="#f1c40f" if sign > 0 else "#5dade2",
                alpha=0.6,
            )
        )
        for x, y in f.goal_posts(side):
            axes.add_patch(Circle((x, y), f.post_radius, color="white"))
    for robot in world.robots.values():
        body = robot.body
        colour = COLOURS[robot.team]
        style = "--" if robot.penalised else "-"
        axes.add_patch(
            Circle(
                (body.x, body.y),
                ROBOT_RADIUS,
                facecolor=colour,
                edgecolor="black",
                linestyle=style,
                alpha=0.4 if body.fallen or robot.penalised else 0.9,
            )
        )
        axes.plot(
            [body.x, body.x + 0.18 * math.cos(body.theta)],
            [body.y, body.y + 0.18 * math.sin(body.theta)],
            color="black",
            linewidth=1.5,
        )
        gaze = body.theta + robot.joints.angle("HeadYaw")
        axes.plot(
            [body.x, body.x + 0.4 * math.cos(gaze)],
            [body.y, body.y + 0.4 * math.sin(gaze)],
            color=colour,
            linewidth=1,
            linestyle=":",
        )
        label = robot.name + (" (fallen)" if body.fallen else "")
        axes.annotate(label, (body.x, body.y + 0.14), ha="center", fontsize=7, color="white")
    axes.add_patch(
        Circle((world.ball.x, world.ball.y), world.ball.radius * 1.5, color="orange", zorder=5)
    )
    score = world.score()
    axes.set_title(
        title or f"t = {world.time:.2f} s   {world.gc.state.name}   A {score['A']} : {score['B']} B"
    )
    axes.set_xlim(-f.carpet_half_length, f.carpet_half_length)
    axes.set_ylim(-f.carpet_half_width, f.carpet_half_width)
    axes.set_aspect("equal")
    axes.axis("off")
    figure.tight_layout()
    target = Path(path)
    figure.savefig(target, dpi=100)
    plt.close(figure)
    return target
