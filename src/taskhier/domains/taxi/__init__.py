"""Dietterich's taxi on Gymnasium's own Taxi-v4: variants, hierarchy, learning problem."""

from taskhier.domains.taxi.env import VARIANTS, TaxiVariant, variant
from taskhier.domains.taxi.hierarchy import TaxiAbstraction, build_flat_taxi, build_taxi
from taskhier.domains.taxi.problem import taxi_problem

__all__ = [
    "VARIANTS",
    "TaxiAbstraction",
    "TaxiVariant",
    "build_flat_taxi",
    "build_taxi",
    "taxi_problem",
    "variant",
]
