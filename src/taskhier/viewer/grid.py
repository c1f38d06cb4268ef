"""The four-room house and taxi episodes in the viewer: `episode_page` turns an episode record
(and optionally a trace and a checkpoint) into one self-contained HTML page.

The page draws the grid, its walls and landmarks, the agent (and taxi's passenger and
destination) at each step with ``grid.js`` in the player shell, and shows the step's
execution tree and the task graph in the side panel. With a checkpoint, the learned value
of the whole task in every cell is a heat map (a toggle), for the step's passenger and
destination in taxi.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from taskhier.core.hierarchy import Hierarchy
from taskhier.domains.episode_record import Episode, Header, read_episode
from taskhier.execution.trace import TickRecord, read_trace
from taskhier.viewer.page import asset, page
from taskhier.viewer.trees import TreeTable, task_graph

#: Simulated seconds per step: Gymnasium's render_fps of both environments (4).
STEP_SECONDS = 0.25


def hierarchy_of(header: Header) -> Hierarchy | None:
    """The hierarchy that acted in a record, rebuilt from its header (for the task graph);
    None when the header does not say enough to rebuild it."""
    policy = header.policy
    if policy.get("kind") == "learned":
        from taskhier.domains.learning_domains import DOMAINS

        domain = DOMAINS.get(header.domain)
        if domain is None or header.variant not in domain.variants or domain.make is None:
            return None
        problem = domain.make(header.variant, True)
        if policy.get("method") == "flat" and problem.flat is not None:
            return Hierarchy(problem.flat, sensors=problem.hierarchy.sensors)
        hierarchy: Hierarchy = problem.hierarchy
        return hierarchy
    if header.domain == "taxi":
        from taskhier.domains.taxi.driver import build_driver

        return build_driver()
    from taskhier.core.actions import Scheme
    from taskhier.domains.fourroom.hierarchy import build_house

    scheme = header.settings.get("scheme", "all")
    return build_house(scheme if scheme in {s.value for s in Scheme} else "all")


def _trace_trees(trace: Path, rows: int) -> dict[int, TickRecord]:
    """The trees of a trace by row: tick k (from 1) chose the action of row k - 1."""
    trees: dict[int, TickRecord] = {}
    for record in read_trace(trace):
        if not 1 <= record.tick < rows:
            raise ValueError(
                f"{trace}: tick {record.tick} has no step in the record (it has {rows - 1} "
                "steps): is this the trace of another episode?"
            )
        trees[record.tick - 1] = record
    return trees


def _heat(episode: Episode, checkpoint: Path) -> dict[str, Any]:
    """The learned values for the heat map, per context the episode passes through."""
    from taskhier.domains.episode_play import Learned, context_of

    learned = Learned.load(checkpoint)
    if learned.config.domain != episode.header.domain:
        raise ValueError(
            f"--checkpoint {checkpoint}: a checkpoint of {learned.config.domain}, but the "
            f"record is a {episode.header.domain} episode"
        )
    contexts = [context_of(step) for step in episode.steps]
    maps = learned.values(contexts)
    every = [v for grid in maps.values() for row in grid for v in row]
    return {
        "maps": maps,
        "context": [",".join(str(v) for v in c) for c in contexts],
        "low": min(every),
        "high": max(every),
        "method": learned.config.method,
        "checkpoint": checkpoint.name,
    }


def episode_data(
    record: Path, trace: Path | None = None, checkpoint: Path | None = None
) -> dict[str, Any]:
    """The page's inline data: the grid, one column per row field (``steps.tree`` a tree's
    number in the `TreeTable` data ``trees``, or None), the task graph and (with a
    checkpoint) the heat map."""
    episode = read_episode(record)
    header, steps = episode.header, episode.steps
    trees = TreeTable()
    by_row = _trace_trees(trace, len(steps)) if trace is not None else {}
    tree_of: list[int | None] = []
    for index, step in enumerate(steps):
        tree = by_row.get(index, step.tree) if trace is not None else step.tree
        tree_of.append(None if tree is None else trees.add(tree))
    hierarchy = hierarchy_of(header)
    taxi = header.domain == "taxi"
    return {
        "domain": header.domain,
        "variant": header.variant,
        "policy": header.policy,
        "settings": header.settings,
        "grid": header.grid.to_json(),
        "seconds": STEP_SECONDS,
        "steps": {
            "x": [s.x for s in steps],
            "y": [s.y for s in steps],
            "passenger": [s.passenger for s in steps] if taxi else None,
            "destination": [s.destination for s in steps] if taxi else None,
            "action": [s.action for s in steps],
            "reward": [s.reward for s in steps],
            "tree": tree_of,
        },
        "trees": trees.data(),
        "graph": task_graph(hierarchy) if hierarchy is not None else None,
        "heat": _heat(episode, checkpoint) if checkpoint is not None else None,
    }


def episode_page(record: Path, trace: Path | None, checkpoint: Path | None) -> str:
    """The HTML text of the viewer of an episode record (`taskhier replay` calls it for the
    format "taskhier-episode-record")."""
    data = episode_data(record, trace, checkpoint)
    name = "four-room house" if data["domain"] == "fourroom" else f"taxi ({data['variant']})"
    return page(f"taskhier: {name}, {record.name}", [asset("grid.js")], data)
