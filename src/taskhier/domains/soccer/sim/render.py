"""Top-down pictures of the match with matplotlib: one moment as PNG, SVG or PDF
(`render`), or a stretch of it as an animated GIF (`write_gif`, matplotlib's Pillow writer).

A picture is drawn from a `Scene` (what one moment shows: robots, ball, game), taken from the
world with `scene_of`. Each picture has a legend below the field (team colours and the
direction each team attacks, the ball) and each robot's label is put beside it where it
covers no robot and no ball (`place_labels`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.animation import PillowWriter
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Rectangle

from taskhier.domains.soccer.sim.field import DEFAULT_FIELD, FieldGeometry
from taskhier.domains.soccer.sim.world import ROBOT_RADIUS, World

COLOURS = {"A": "#1f5fbf", "B": "#c0392b"}
JERSEYS = {"A": "blue", "B": "red"}
BALL_SHOWN = 0.05
#: Label size in field metres (font 7 at the default figure size): per character, height.
CHAR_WIDTH = 0.065
LABEL_HEIGHT = 0.13
#: Where a label may go, tried in order: above, below, right, left of its robot (m).
OFFSETS = ((0.0, 0.2), (0.0, -0.2), (0.24, 0.0), (-0.24, 0.0), (0.2, 0.2), (-0.2, -0.2))


@dataclass(frozen=True)
class RobotMark:
    """A robot as a picture shows it: place, heading, gaze (rad, None if unknown), status."""

    name: str
    team: str
    x: float
    y: float
    theta: float
    status: str = "up"
    gaze: float | None = None


@dataclass(frozen=True)
class Scene:
    """One moment of a match as a picture shows it."""

    t: float
    robots: tuple[RobotMark, ...]
    ball: tuple[float, float]
    game: str = ""
    score: Mapping[str, int] = field(default_factory=lambda: {"A": 0, "B": 0})
    #: Per team, +1 when it attacks +x, -1 when it attacks -x.
    attack: Mapping[str, int] = field(default_factory=lambda: {"A": 1, "B": -1})
    teams: Mapping[str, str] = field(default_factory=dict)


def _status(robot: Any) -> str:
    if robot.penalised:
        return "penalised"
    if robot.body.fallen is not None:
        return "getting up" if robot.body.getup_progress > 0 else "fallen"
    return "up"


def scene_of(world: World, teams: Mapping[str, str] | None = None) -> Scene:
    """The world's moment as a `Scene` (`teams` names the teams in the legend)."""
    robots = tuple(
        RobotMark(
            r.name,
            r.team,
            r.body.x,
            r.body.y,
            r.body.theta,
            _status(r),
            r.body.theta + r.joints.angle("HeadYaw"),
        )
        for r in world.robots.values()
    )
    return Scene(
        world.time,
        robots,
        (world.ball.x, world.ball.y),
        world.gc.state.name,
        world.score(),
        {t: -round(world.own_goal_sign(t)) for t in ("A", "B")},
        dict(teams or {}),
    )


Box = tuple[float, float, float, float]


def _hits(box: Box, x: float, y: float, r: float) -> bool:
    """Whether the box (xmin, ymin, xmax, ymax) and the disc at (x, y) of radius r meet."""
    nx = min(max(x, box[0]), box[2])
    ny = min(max(y, box[1]), box[3])
    return (nx - x) ** 2 + (ny - y) ** 2 < r * r


def label_box(x: float, y: float, text: str) -> Box:
    """The field area (m) a label centred at (x, y) takes."""
    half = CHAR_WIDTH * len(text) / 2
    return (x - half, y - LABEL_HEIGHT / 2, x + half, y + LABEL_HEIGHT / 2)


def place_labels(
    robots: Sequence[tuple[float, float]],
    labels: Sequence[str],
    ball: tuple[float, float] | None = None,
) -> list[tuple[float, float]]:
    """A centre for each robot's label, beside it, covering no robot, no ball and no label
    placed before (the first offset in `OFFSETS` that does; above it when none does)."""
    discs = [(x, y, ROBOT_RADIUS) for x, y in robots]
    if ball is not None:
        discs.append((ball[0], ball[1], BALL_SHOWN))
    placed: list[Box] = []
    out = []
    for (x, y), text in zip(robots, labels, strict=True):
        chosen = (x + OFFSETS[0][0], y + OFFSETS[0][1])
        for dx, dy in OFFSETS:
            box = label_box(x + dx, y + dy, text)
            clear = not any(_hits(box, *disc) for disc in discs)
            apart = not any(
                box[0] < o[2] and o[0] < box[2] and box[1] < o[3] and o[1] < box[3] for o in placed
            )
            if clear and apart:
                chosen = (x + dx, y + dy)
                break
        placed.append(label_box(*chosen, text))
        out.append(chosen)
    return out


class Canvas:
    """A figure with the field drawn once; `show` draws a scene's robots, ball, labels and
    legend over it (replacing the last scene's)."""

    def __init__(self, geometry: FieldGeometry = DEFAULT_FIELD, dpi: int = 100) -> None:
        self.geometry = geometry
        self.dpi = dpi
        self.figure, self.axes = plt.subplots(figsize=(8.0, 6.2))
        self.figure.subplots_adjust(left=0.01, right=0.99, top=0.93, bottom=0.1)
        self._field()
        self._drawn: list[Any] = []

    def _field(self) -> None:
        f, axes = self.geometry, self.axes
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
        axes.set_xlim(-f.carpet_half_length, f.carpet_half_length)
        axes.set_ylim(-f.carpet_half_width, f.carpet_half_width)
        axes.set_aspect("equal")
        axes.axis("off")

    def show(self, scene: Scene, title: str | None = None) -> None:
        """Draw `scene` (robots, ball, labels, title and legend)."""
        for artist in self._drawn:
            artist.remove()
        self._drawn = []
        axes, add = self.axes, self._drawn.append
        for robot in scene.robots:
            colour = COLOURS[robot.team]
            down = robot.status != "up"
            add(
                axes.add_patch(
                    Circle(
                        (robot.x, robot.y),
                        ROBOT_RADIUS,
                        facecolor=colour,
                        edgecolor="black",
                        linestyle="--" if robot.status == "penalised" else "-",
                        alpha=0.45 if down else 0.95,
                        zorder=3,
                    )
                )
            )
            tip = (robot.x + 0.18 * math.cos(robot.theta), robot.y + 0.18 * math.sin(robot.theta))
            add(axes.plot([robot.x, tip[0]], [robot.y, tip[1]], color="black", lw=1.5, zorder=4)[0])
            if robot.gaze is not None:
                gaze = (robot.x + 0.4 * math.cos(robot.gaze), robot.y + 0.4 * math.sin(robot.gaze))
                add(
                    axes.plot([robot.x, gaze[0]], [robot.y, gaze[1]], color=colour, lw=1, ls=":")[0]
                )
        labels = [r.name + ("" if r.status == "up" else f" ({r.status})") for r in scene.robots]
        spots = place_labels([(r.x, r.y) for r in scene.robots], labels, scene.ball)
        for text, (x, y) in zip(labels, spots, strict=True):
            add(
                axes.text(x, y, text, ha="center", va="center", fontsize=7, color="white", zorder=6)
            )
        add(
            axes.add_patch(
                Circle(scene.ball, BALL_SHOWN, facecolor="orange", edgecolor="black", zorder=5)
            )
        )
        score = scene.score
        axes.set_title(
            title or f"t = {scene.t:.2f} s   {scene.game}   A {score['A']} : {score['B']} B",
            fontsize=11,
        )
        add(self._legend(scene))

    def _legend(self, scene: Scene) -> Any:
        """Team colours with the direction each attacks, and the ball, below the field."""
        handles = []
        for team in ("A", "B"):
            arrow = "→" if scene.attack.get(team, 1) > 0 else "←"
            name = scene.teams.get(team, f"team {team}")
            handles.append(
                Line2D(
                    [],
                    [],
                    marker="o",
                    ls="",
                    markersize=9,
                    markerfacecolor=COLOURS[team],
                    markeredgecolor="black",
                    label=f"{team}: {name} ({JERSEYS[team]}), attacks {arrow}",
                )
            )
        handles.append(
            Line2D(
                [],
                [],
                marker="o",
                ls="",
                markerfacecolor="orange",
                markeredgecolor="black",
                label="ball",
            )
        )
        return self.figure.legend(
            handles=handles, loc="lower center", ncol=3, frameon=False, fontsize=9
        )

    def save(self, path: Path) -> Path:
        """Write the figure as it is now."""
        self.figure.savefig(path, dpi=self.dpi)
        return path

    def close(self) -> None:
        """Free the figure."""
        plt.close(self.figure)


def render(
    world: World,
    path: str | Path,
    *,
    title: str | None = None,
    teams: Mapping[str, str] | None = None,
) -> Path:
    """Field lines, goals, the ball, and each robot with its heading, camera direction,
    penalty and fall state, with a legend (`teams` names the teams)."""
    canvas = Canvas(world.field)
    try:
        canvas.show(scene_of(world, teams), title)
        return canvas.save(Path(path))
    finally:
        canvas.close()


def write_gif(scenes: Sequence[Scene], path: str | Path, *, fps: int = 10) -> Path:
    """An animated GIF of `scenes`, `fps` frames a second (matplotlib's Pillow writer)."""
    if not scenes:
        raise ValueError(f"{path}: no moment of the match to animate")
    target = Path(path)
    canvas = Canvas(dpi=70)
    try:
        writer = PillowWriter(fps=fps)
        with writer.saving(canvas.figure, str(target), dpi=canvas.dpi):
            for scene in scenes:
                canvas.show(scene)
                writer.grab_frame()
    finally:
        canvas.close()
    return target
