"""Exceptions of the fuzzy inference subpackage."""

from __future__ import annotations

__all__ = ["FuzzyConfigError"]


class FuzzyConfigError(ValueError):
    """An invalid fuzzy-system description.

    Raised at construction time (membership functions, variables, rules, systems) and for
    wrong keyword inputs to :meth:`fuzzysmc.fuzzy.FuzzySystem.evaluate`. The message names the
    offending item, for example ``"rules[3]: unknown term 'XL' of variable 'e' (known: N, Z, P)"``,
    so that callers (the scenario loader) can prefix their own key path.
    """
