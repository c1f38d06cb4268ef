"""Algorithm 1 (the role module) on a table of cases, and against its hand-coded version."""

import pytest

from taskhier.policies import (
    ALGORITHM_1,
    ROLE_CONSTANTS,
    DecisionTree,
    RoleState,
    hand_coded_role,
    random_role_states,
    role_tree,
)

T1, T2 = ROLE_CONSTANTS["T1"], ROLE_CONSTANTS["T2"]

CASES = [
    # (role, last_role, ball_dist, other_dist) -> action, state
    ((None, "striker", 5.0, 0.0), "striker", "no-role"),
    ((None, "supporter", 0.0, 5.0), "striker", "no-role"),
    # a striker stays striker until it is more than T1 farther than the other player
    (("striker", "striker", 1.0, 2.0), "striker", "striker-keeps"),
    (("striker", "striker", 1.0 + T1, 1.0), "striker", "striker-keeps"),
    (("striker", "striker", 1.0 + T1 + 0.01, 1.0), "supporter", "striker-yields"),
    # a supporter becomes striker when it is less than T2 farther
    (("supporter", "supporter", 1.0 + T2 - 0.01, 1.0), "striker", "supporter-takes-over"),
    (("supporter", "supporter", 0.5, 3.0), "striker", "supporter-takes-over"),
    (("supporter", "supporter", 1.0 + T2, 1.0), "supporter", "supporter-keeps"),
    (("supporter", "supporter", 4.0, 1.0), "supporter", "supporter-keeps"),
    # the hysteresis band T2 <= ball_dist - other_dist <= T1 keeps the last role
    (("striker", "striker", 1.3, 1.0), "striker", "striker-keeps"),
    (("supporter", "supporter", 1.3, 1.0), "supporter", "supporter-keeps"),
    (("striker", "supporter", 1.3, 1.0), "supporter", "supporter-keeps"),
]


@pytest.mark.parametrize(("values", "action", "state"), CASES)
def test_algorithm_1_on_a_table_of_cases(
    values: tuple[str | None, str, float, float], action: str, state: str
) -> None:
    tree = role_tree()
    role = RoleState(*values)
    assert tree.decide(role._asdict()) == action
    assert tree.leaf_for(role._asdict()).state == state
    assert tree.as_policy()(role) == action
    assert tree.compile("mapping", returns="state")(role._asdict()) == state
    assert hand_coded_role(role) == action


def test_the_tree_and_the_hand_coded_module_agree_everywhere() -> None:
    policy = role_tree().as_policy()
    for state in random_role_states(2000, seed=3):
        assert policy(state) == hand_coded_role(state)


def test_the_text_reads_like_the_paper() -> None:
    tree = role_tree()
    assert tree.variables == ("ball_dist", "last_role", "other_dist", "role")
    assert dict(tree.constants) == ROLE_CONSTANTS
    assert tree.n_leaves == 5 and tree.depth == 3
    assert DecisionTree.parse(str(tree), ROLE_CONSTANTS) == tree
    assert ALGORITHM_1.splitlines()[0] == "if role is None: striker  [no-role]"


def test_other_thresholds_change_the_band() -> None:
    wide = role_tree({"T1": 2.0, "T2": 0.2})
    assert wide.decide(RoleState("striker", "striker", 2.5, 1.0)._asdict()) == "striker"
