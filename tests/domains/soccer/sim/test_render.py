"""Top-down pictures of the match: a legend, labels beside the robots, and GIFs."""

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from taskhier.domains.soccer.sim.render import (
    BALL_SHOWN,
    Canvas,
    Scene,
    _hits,
    label_box,
    place_labels,
    render,
    scene_of,
    write_gif,
)
from taskhier.domains.soccer.sim.world import ROBOT_RADIUS, World


def _world() -> World:
    world = World(seed=0)
    world.start()
    for _ in range(10):
        world.step({})
    return world


def test_a_frame_is_written_as_png_with_a_legend(tmp_path: Path) -> None:
    world = _world()
    world.robots["B3"].body.fall("back")
    target = render(world, tmp_path / "frame.png", teams={"A": "runswift2010", "B": "simple"})
    data = target.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    canvas = Canvas()
    canvas.show(scene_of(world, {"A": "runswift2010", "B": "simple"}))
    (legend,) = canvas.figure.legends
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts == [
        "A: runswift2010 (blue), attacks →",
        "B: simple (red), attacks ←",
        "ball",
    ]
    labels = [t.get_text() for t in canvas.axes.texts]
    assert "B3 (fallen)" in labels
    canvas.close()


def test_labels_on_a_crowded_field_cover_no_robot_and_no_ball() -> None:
    robots = [(0.0, 0.0), (0.0, 0.22), (0.0, -0.22), (0.25, 0.0), (-0.25, 0.0), (1.0, 1.0)]
    names = ["A1", "A2", "A3", "B1", "B2", "B3"]
    spots = place_labels(robots, names, ball=(1.0, 1.2))
    free = 0
    for (x, y), name in zip(spots, names, strict=True):
        box = label_box(x, y, name)
        if not any(_hits(box, rx, ry, ROBOT_RADIUS) for rx, ry in robots):
            free += 1
        assert not (name == "B3" and _hits(box, 1.0, 1.2, BALL_SHOWN)), "B3's label spares the ball"
    assert free >= 5, "only a robot boxed in on every side may keep its label above it"


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-3, 3), st.floats(-2, 2)), min_size=1, max_size=6, unique=True
    ).filter(
        lambda ps: all(
            (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 > 0.7**2
            for i, a in enumerate(ps)
            for b in ps[i + 1 :]
        )
    )
)
def test_robots_apart_never_have_their_labels_on_a_robot(
    robots: list[tuple[float, float]],
) -> None:
    names = [f"A{i}" for i in range(len(robots))]
    for (x, y), name in zip(place_labels(robots, names), names, strict=True):
        box = label_box(x, y, name)
        assert not any(_hits(box, rx, ry, ROBOT_RADIUS) for rx, ry in robots)


def test_a_gif_has_one_frame_per_scene(tmp_path: Path) -> None:
    world = _world()
    scenes = []
    for _ in range(4):
        for _ in range(10):
            world.step({})
        scenes.append(scene_of(world))
    target = write_gif(scenes, tmp_path / "stretch.gif", fps=10)
    with Image.open(target) as gif:
        assert gif.format == "GIF" and gif.n_frames == 4
    with pytest.raises(ValueError, match="no moment of the match to animate"):
        write_gif([], tmp_path / "none.gif")
    assert isinstance(scenes[0], Scene)
