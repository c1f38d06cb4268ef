"""Learning rates per entry visit: the first update sets the entry, later ones decay."""

import pytest

from taskhier.learning.rates import Rate
from taskhier.learning.tables import UNTRIED, ValueTable, known


def test_the_first_update_sets_an_entry_whatever_the_schedule() -> None:
    for rate in (Rate(0.1), Rate(0.5, "visits", visits=3)):
        assert rate(1) == 1.0
        table = ValueTable("C", rate=rate)
        table.update("k", -7.0)
        assert table.get("k") == -7.0 and table.visits["k"] == 1


def test_a_visits_schedule_decays_with_each_entrys_own_count() -> None:
    rate = Rate(1.0, "visits", visits=10)
    assert [rate(n) for n in (2, 11, 91)] == pytest.approx([10 / 11, 10 / 20, 10 / 100])
    assert Rate(1.0, "visits", visits=10, minimum=0.2)(1000) == 0.2
    assert Rate(0.3)(1000) == 0.3, "a constant rate stays"
    table = ValueTable("C", rate=rate)
    for target in (0.0, 11.0, 0.0):
        table.update("a", target)
    table.update("b", 4.0)
    assert table.visits == {"a": 3, "b": 1}
    assert table.get("a") == pytest.approx(10 / 11 * 11 * (1 - 10 / 12)), "α₂ then α₃"
    assert table.get("b") == 4.0


def test_an_untried_entry_reads_below_every_learned_value_and_as_zero_for_a_target() -> None:
    table = ValueTable("C")
    assert table.get("never") == UNTRIED and len(table) == 0
    assert known(UNTRIED - 5.0) == 0.0 and known(-3.5) == -3.5


@pytest.mark.parametrize(
    ("kwargs", "says"),
    [
        ({"alpha": 0.0}, "alpha must be in"),
        ({"alpha": 0.5, "kind": "harmonic"}, "schedule must be one of constant, visits"),
        ({"alpha": 0.5, "kind": "visits", "visits": 0.0}, "visits must be a positive"),
        ({"alpha": 0.5, "kind": "visits", "minimum": 0.6}, "minimum rate must be in"),
    ],
)
def test_a_bad_schedule_is_refused_naming_the_fault(kwargs: dict[str, object], says: str) -> None:
    with pytest.raises(ValueError, match=says):
        Rate(**kwargs)  # type: ignore[arg-type]


def test_a_tabled_schedule_gives_the_rates_it_computes_bit_for_bit() -> None:
    for rate in (Rate(0.5), Rate(1.0, "visits", visits=10, minimum=0.01)):
        table = rate.table()
        assert table is rate.table(), "one table per schedule"
        assert table == [rate(n) for n in range(len(table))]
    entries = ValueTable("C", rate=Rate(1.0, "visits", visits=10))
    for n in range(1, 5000):
        entries.update("a", float(n % 7))
    assert entries.visits["a"] == 4999, "visits past the table compute their rate"
