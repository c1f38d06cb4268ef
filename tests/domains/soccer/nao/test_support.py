"""Which foot bears the weight, and how the pelvis moves over planted feet."""

from __future__ import annotations

import math

import pytest

from taskhier.domains.soccer.nao.support import LIFT_THRESHOLD, load_share, support_motion


def test_the_longer_leg_bears_the_weight_and_nearly_equal_legs_share_it() -> None:
    assert load_share(0.23, 0.23) == 0.5
    assert load_share(0.23, 0.23 - LIFT_THRESHOLD) == 1.0
    assert load_share(0.20, 0.23) == 0.0
    assert load_share(0.23, 0.23 - LIFT_THRESHOLD / 2) == pytest.approx(0.75)


def test_a_planted_foot_moving_back_moves_the_pelvis_forward() -> None:
    before = (0.03, 0.05, 0.0, -0.03, -0.05, 0.0)
    after = (-0.02, 0.05, 0.0, 0.03, -0.05, 0.0)
    assert support_motion(before, after, 1.0) == pytest.approx((0.05, 0.0, 0.0))
    # Shared weight: the feet's opposite motions cancel but for the bearing shares.
    assert support_motion(before, after, 0.5) == pytest.approx((-0.005, 0.0, 0.0))


def test_a_planted_foot_turning_inwards_turns_the_pelvis_the_other_way() -> None:
    before = (0.0, 0.05, 0.0, 0.0, -0.05, 0.0)
    after = (0.0, 0.05, -0.2, 0.0, -0.05, 0.2)
    forward, left, turn = support_motion(before, after, 1.0)
    assert turn == pytest.approx(0.2)
    # The pelvis turns left about the left foot, so it swings forward and a little left.
    assert (forward, left) == pytest.approx((0.05 * math.sin(0.2), 0.05 - 0.05 * math.cos(0.2)))


def test_each_bearing_foot_counts_by_its_share_of_the_weight() -> None:
    before = (0.03, 0.05, 0.1, -0.02, -0.05, -0.1)
    after = (-0.01, 0.06, -0.05, 0.02, -0.04, 0.15)
    left_alone = support_motion(before, after, 1.0)
    right_alone = support_motion(before, after, 0.0)
    # The right foot alone: it moved forward and outwards and turned outwards (+0.25).
    assert right_alone[2] == pytest.approx(-0.25)
    assert left_alone[2] == pytest.approx(0.15)
    for share in (0.25, 0.5, 0.9):
        mixed = support_motion(before, after, share)
        pairs = zip(left_alone, right_alone, strict=True)
        expected = [share * a + (1.0 - share) * b for a, b in pairs]
        assert mixed == pytest.approx(expected, abs=1e-15)
    # A foot without weight is not counted, whatever it did.
    assert support_motion(before, (*after[:3], 9.0, 9.0, 9.0), 1.0) == left_alone
