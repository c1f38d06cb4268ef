"""The indented text form: parsing, printing, round trips, and errors with line numbers."""

import textwrap

import pytest

from taskhier.policies import ALGORITHM_1, ROLE_CONSTANTS, Branch, DecisionTree, Leaf


def test_algorithm_1_parses_into_the_expected_nodes() -> None:
    tree = DecisionTree.parse(ALGORITHM_1, ROLE_CONSTANTS)
    expected = Branch(
        "role is None",
        Leaf("striker", "no-role"),
        Branch(
            "last_role == 'striker'",
            Branch(
                "ball_dist > other_dist + T1",
                Leaf("supporter", "striker-yields"),
                Leaf("striker", "striker-keeps"),
            ),
            Branch(
                "ball_dist < other_dist + T2",
                Leaf("striker", "supporter-takes-over"),
                Leaf("supporter", "supporter-keeps"),
            ),
        ),
    )
    assert tree.root == expected


def test_printing_uses_elif_and_round_trips() -> None:
    tree = DecisionTree.parse(ALGORITHM_1, ROLE_CONSTANTS)
    assert str(tree) == textwrap.dedent(
        """\
        if role is None: striker  [no-role]
        elif last_role == 'striker':
            if ball_dist > other_dist + T1: supporter  [striker-yields]
            else: striker  [striker-keeps]
        elif ball_dist < other_dist + T2: striker  [supporter-takes-over]
        else: supporter  [supporter-keeps]"""
    )
    assert DecisionTree.parse(str(tree), ROLE_CONSTANTS) == tree


def test_comments_blank_lines_quoted_labels_and_indented_text() -> None:
    text = """
        # the whole tree may be indented
        if mode == 'a#b':   # a '#' inside a string is not a comment
            'kick ball'  [ near ]

        else:
            if x > 1: wait.long-1
            else: "else"
    """
    tree = DecisionTree.parse(text)
    assert tree.leaves == (Leaf("kick ball", "near"), Leaf("wait.long-1"), Leaf("else"))
    assert (
        str(tree) == "if mode == 'a#b': 'kick ball'  [near]\nelif x > 1: wait.long-1\nelse: 'else'"
    )
    assert DecisionTree.parse(str(tree)) == tree


def test_a_single_leaf_is_a_tree() -> None:
    tree = DecisionTree.parse("idle  [resting]\n")
    assert tree.root == Leaf("idle", "resting") and tree.variables == ()
    assert str(tree) == "idle  [resting]"


def test_non_string_actions_print_by_name() -> None:
    tree = DecisionTree(Branch("x > 1", Leaf(3), Leaf(("a", 1))))
    assert str(tree) == "if x > 1: 3\nelse: \"('a', 1)\""


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty decision tree"),
        ("# nothing\n\n", "empty decision tree"),
        ("if x > 1: a\n", "line 1: 'if' without 'else'"),
        ("if x > 1: a\nb\n", "line 1: 'if' without 'else'"),
        ("if x > 1: a\n    b\nelse: c\n", "line 2: indentation does not match the 'if' at line 1"),
        ("if x > 1: a\nif x > 2: b\nelse: c\n", "line 1: 'if' without 'else'"),
        ("a\nb\n", "line 2: unexpected line after the end of the tree"),
        ("elif x: a\n", "line 1: 'elif' without a matching 'if'"),
        ("if x > 1:\nelse: b\n", "line 1: expected an indented node"),
        ("if x > 1:\n    a\n  else: b\n", "line 3: indentation does not match the 'if' at line 1"),
        ("if x > 1:\n    a\n    b\nelse: c\n", "line 3: a block holds one node"),
        ("if x > 1:\n    a\n        b\nelse: c\n", "line 3: unexpected indentation"),
        ("if x > 1: a\nelse:\n\tb\n", "line 3: a tab in the indentation"),
        ("if x > 1 a\nelse: b\n", "line 1: expected ':' after the condition of 'if'"),
        ("if : a\nelse: b\n", "line 1: 'if' without a condition"),
        ("if x > 1: a\nelse b\n", "line 2: expected ':' after 'else'"),
        ("if x > 1: if y: a\nelse: b\n", "line 1: a nested 'if' goes on its own line"),
        ("if x > 1: kick ball\nelse: b\n", "line 1: invalid leaf 'kick ball'"),
        ("if x > 1: a\nelse: b [ ]\n", "line 2: a leaf's state name must be a non-empty"),
        ("if x ** 2 > 1: a\nelse: b\n", "line 1: invalid expression 'x ** 2 > 1'"),
    ],
)
def test_errors_give_line_numbers(text: str, message: str) -> None:
    with pytest.raises(ValueError) as err:
        DecisionTree.parse(text)
    assert message in str(err.value)


def test_declared_variables_catch_unknown_names_with_their_line() -> None:
    text = "if ball_dist > other_dist + T1: a\nelif bal_dist < 1: b\nelse: c\n"
    with pytest.raises(ValueError, match="line 2: unknown name 'bal_dist' in condition"):
        DecisionTree.parse(text, {"T1": 0.5}, variables=["ball_dist", "other_dist"])
    tree = DecisionTree.parse(text.replace("bal_dist", "ball_dist"), {"T1": 0.5})
    assert tree.variables == ("ball_dist", "other_dist")
