"""Top-down pictures of the match."""

from pathlib import Path

from taskhier.domains.soccer.sim.render import render
from taskhier.domains.soccer.sim.world import World


def test_a_frame_is_written_as_png(tmp_path: Path) -> None:
    world = World(seed=0)
    world.start()
    for _ in range(10):
        world.step({})
    world.robots["B3"].body.fall("back")
    target = render(world, tmp_path / "frame.png")
    data = target.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
