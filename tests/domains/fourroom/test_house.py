"""The House → X ⊗ Y controller: escapes, lock-in, recovery by polling (paper §II-F)."""

from hypothesis import given, settings
from hypothesis import strategies as st

from taskhier.domains.fourroom.run import run_episode

CELLS = [(x, y) for x in range(10) for y in range(10)]
#: Longest hand-coded route: lower-right → upper-right → upper-left → out.
LONGEST_ROUTE = 20


def test_every_start_cell_escapes_in_both_modes_under_every_scheme() -> None:
    for mode in ("polling", "hierarchical"):
        for scheme in ("all", "any", "continue"):
            for cell in CELLS:
                result = run_episode(cell, mode=mode, scheme=scheme, max_steps=LONGEST_ROUTE)
                assert result.escaped, (mode, scheme, cell)
                assert result.interruptions == 0 or scheme != "all"


def test_under_all_the_house_exits_with_the_robot() -> None:
    for cell in CELLS:
        result = run_episode(cell, scheme="all")
        assert result.escaped and result.hierarchy_exited, cell


def test_all_makes_the_early_child_wait() -> None:
    trees = []
    run_episode((9, 9), scheme="all", on_tick=lambda record, env: trees.append(record))
    third = trees[2].statuses()
    assert third == {"House": "running", "House/X": "running", "House/Y": "waiting"}
    assert trees[2].node("House/Y").action == "null"  # type: ignore[union-attr]
    assert [r.node("House").state for r in trees] == ["upper-right"] * 5 + ["upper-left"] * 3  # type: ignore[union-attr]


def test_hierarchical_execution_locks_in_after_a_teleport() -> None:
    locked = run_episode((0, 5), mode="hierarchical", teleports={2: (7, 3)}, max_steps=100)
    assert not locked.escaped and locked.locked_in
    assert locked.path[-1] == (5, 4), "X pushes left and Y pushes up, both into walls"
    assert locked.interruptions == 0


def test_polling_recovers_from_the_same_teleport() -> None:
    recovered = run_episode((0, 5), mode="polling", teleports={2: (7, 3)}, max_steps=100)
    assert recovered.escaped and recovered.steps == 10
    assert recovered.interruptions == 2, "X and Y of the stale ⊗ were interrupted"


def test_polling_escapes_from_every_start_cell_with_random_perturbation() -> None:
    for index, cell in enumerate(CELLS):
        result = run_episode(cell, mode="polling", perturb=0.05, seed=index, max_steps=400)
        assert result.escaped, cell


@settings(max_examples=150, deadline=None)
@given(
    start=st.sampled_from(CELLS),
    scheme=st.sampled_from(["all", "any", "continue"]),
    jumps=st.lists(st.tuples(st.integers(1, 30), st.sampled_from(CELLS)), max_size=4),
)
def test_polling_escapes_within_a_bound_after_any_teleports(
    start: tuple[int, int], scheme: str, jumps: list[tuple[int, tuple[int, int]]]
) -> None:
    teleports = dict(jumps)
    bound = max(teleports, default=0) + LONGEST_ROUTE
    result = run_episode(start, mode="polling", scheme=scheme, teleports=teleports, max_steps=bound)
    assert result.escaped, (start, teleports)
