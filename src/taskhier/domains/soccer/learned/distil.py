"""A decision tree distilled from the learned kick values (paper §II-E): the views the
learner observed, each labelled with its cell's greedy action, fitted by CART and converted
into the library's tree, readable in the text form and usable as the Striker's chooser."""

from __future__ import annotations

from typing import Final

from taskhier.domains.soccer.learned.features import FEATURES
from taskhier.domains.soccer.learned.training import KickLearner
from taskhier.policies import Distillation, distil

#: Cells visited fewer times than this are left out: their values say little.
MIN_VISITS: Final = 3


def distil_kick(
    learner: KickLearner, *, max_depth: int = 5, min_samples_leaf: int = 4, seed: int = 0
) -> Distillation:
    """CART over the observed views of every cell visited at least :data:`MIN_VISITS` times,
    each labelled with the greedy action of its cell; agreement is on held-out views."""
    policy = learner.policy()
    samples, actions = [], []
    for cell, views in sorted(learner.views.items()):
        if sum(learner.visits.get(cell, ())) < MIN_VISITS:
            continue
        action = policy.action_in(cell)
        for view in views:
            samples.append(view)
            actions.append(action)
    if len(set(actions)) < 2:
        raise ValueError(
            f"the learned values choose {set(actions) or 'nothing'} everywhere: train longer "
            "before distilling"
        )
    return distil(
        samples,
        actions,
        features=FEATURES,
        max_depth=max_depth,
        min_samples_leaf=min_samples_leaf,
        seed=seed,
    )
