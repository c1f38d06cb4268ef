"""Rules and DOT pictures of a tree."""

from taskhier.policies import Branch, DecisionTree, Leaf, role_tree


def test_one_rule_per_leaf_with_negated_conditions() -> None:
    assert role_tree().rules() == [
        "IF role is None THEN striker [no-role]",
        "IF role is not None AND last_role == 'striker' AND ball_dist > other_dist + T1 "
        "THEN supporter [striker-yields]",
        "IF role is not None AND last_role == 'striker' AND ball_dist <= other_dist + T1 "
        "THEN striker [striker-keeps]",
        "IF role is not None AND last_role != 'striker' AND ball_dist < other_dist + T2 "
        "THEN striker [supporter-takes-over]",
        "IF role is not None AND last_role != 'striker' AND ball_dist >= other_dist + T2 "
        "THEN supporter [supporter-keeps]",
    ]


def test_compound_conditions_are_parenthesised_in_rules() -> None:
    tree = DecisionTree(
        Branch("a > 1 or b > 1", Leaf("x"), Branch("0 < c < 1", Leaf("y"), Leaf("z")))
    )
    assert tree.rules() == [
        "IF (a > 1 or b > 1) THEN x",
        "IF not (a > 1 or b > 1) AND 0 < c < 1 THEN y",
        "IF not (a > 1 or b > 1) AND not 0 < c < 1 THEN z",
    ]
    assert DecisionTree(Leaf("idle")).rules() == ["ALWAYS idle"]


def test_dot_has_a_node_per_tree_node_and_yes_no_edges() -> None:
    dot = role_tree().to_dot("role")
    assert dot.startswith('digraph "role" {')
    assert dot.rstrip().endswith("}")
    assert dot.count("shape=box") == 4 and dot.count("shape=ellipse") == 5
    assert dot.count('[label="yes"]') == 4 and dot.count('[label="no", style=dashed]') == 4
    assert 'n0 [shape=box, label="role is None"];' in dot
    assert 'n1 [shape=ellipse, label="striker\\n[no-role]"];' in dot
    assert "n0 -> n1" in dot and "n0 -> n2" in dot


def test_dot_escapes_quotes_and_draws_shared_leaves_apart() -> None:
    leaf = Leaf('say "hi"')
    dot = DecisionTree(Branch("x > 1", leaf, leaf)).to_dot()
    assert 'label="say \\"hi\\""' in dot
    assert "n1 [shape=ellipse" in dot and "n2 [shape=ellipse" in dot
