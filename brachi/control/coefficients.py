"""The coefficient defaulting rule: which value each coefficient of a behaviour tree takes."""

from __future__ import annotations

from collections.abc import Mapping

from brachi.config.models import BehaviourTree, Scenario


def resolve_coefficients(scenario: Scenario, tree: BehaviourTree,
                         *values: Mapping[str, float] | None) -> dict[str, float]:
    """Every coefficient of the tree: 1, then the scenario's initial values, then each of
    `values` in turn (a later mapping wins; None is skipped)."""
    coeffs = dict.fromkeys(tree.coefficient_names(), 1.0)
    coeffs.update(scenario.coefficients)
    for layer in values:
        coeffs.update(layer or {})
    return coeffs
