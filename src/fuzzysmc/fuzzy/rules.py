"""Textual fuzzy rules.

Grammar (keywords case-insensitive, identifiers case-sensitive, any whitespace between tokens)::

    rule   := "if" clause ("and" clause)* "then" clause
    clause := IDENTIFIER "is" IDENTIFIER

for example ``"if e is N and e_dot is Z then lam is S"`` (Table 1 of the paper). An input that a
rule does not mention is a don't-care: the rule fires regardless of it. Whether the names exist is
checked by :class:`fuzzysmc.fuzzy.FuzzySystem`, not by the parser.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from fuzzysmc.fuzzy.errors import FuzzyConfigError
from fuzzysmc.fuzzy.variable import RESERVED_WORDS, check_identifier

__all__ = ["Rule", "parse_rule"]

_TOKEN = re.compile(r"\s*(?:([A-Za-z_][A-Za-z0-9_]*)|(\S))")


@dataclass(frozen=True, slots=True)
class Rule:
    """A fuzzy rule ``if v1 is t1 and ... then out is t``.

    Parameters
    ----------
    antecedents : tuple of (str, str)
        ``(variable, term)`` pairs joined by the conjunction; at least one.
    consequent : tuple of (str, str)
        ``(output variable, term)``.
    text : str, default ""
        Source text; when empty, the canonical rendering (:meth:`render`) is stored. Not part of
        equality: rules with the same clauses compare equal whatever their spelling.

    Raises
    ------
    FuzzyConfigError
        If there is no antecedent or a name is not an identifier.

    Examples
    --------
    >>> Rule((("e", "N"), ("e_dot", "N")), ("lam", "VS")).text
    'if e is N and e_dot is N then lam is VS'
    """

    antecedents: tuple[tuple[str, str], ...]
    consequent: tuple[str, str]
    text: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        antecedents = tuple(tuple(pair) for pair in self.antecedents)
        if not antecedents:
            raise FuzzyConfigError("rule without antecedent (need at least 'if <var> is <term>')")
        for pair in (*antecedents, tuple(self.consequent)):
            if len(pair) != 2:
                raise FuzzyConfigError(f"rule clause must be a (variable, term) pair, got {pair!r}")
            check_identifier(pair[0], "rule variable name")
            check_identifier(pair[1], "rule term name")
        object.__setattr__(self, "antecedents", antecedents)
        object.__setattr__(self, "consequent", tuple(self.consequent))
        if not self.text:
            object.__setattr__(self, "text", self.render())

    @property
    def variables(self) -> tuple[str, ...]:
        """Antecedent variable names, in the order written."""
        return tuple(v for v, _ in self.antecedents)

    def render(self) -> str:
        """Canonical text ``if v is t and ... then out is t`` (parses back to an equal rule)."""
        lhs = " and ".join(f"{v} is {t}" for v, t in self.antecedents)
        return f"if {lhs} then {self.consequent[0]} is {self.consequent[1]}"

    def __str__(self) -> str:
        return self.text


def _tokens(text: str) -> list[tuple[str, int, bool]]:
    """Split ``text`` into ``(token, column, is_identifier)`` triples (1-based columns)."""
    out: list[tuple[str, int, bool]] = []
    pos = 0
    stripped_end = len(text.rstrip())
    while pos < stripped_end:
        match = _TOKEN.match(text, pos)
        if match is None:  # pragma: no cover - the pattern matches any non-space character
            break
        ident, other = match.group(1), match.group(2)
        start = match.start(1) if ident is not None else match.start(2)
        out.append((ident if ident is not None else other, start + 1, ident is not None))
        pos = match.end()
    return out


def parse_rule(text: str) -> Rule:
    """Parse ``if <var> is <term> (and <var> is <term>)* then <var> is <term>``.

    Parameters
    ----------
    text : str
        Rule text. Keywords ``if``, ``and``, ``then``, ``is`` are case-insensitive; variable and
        term names are case-sensitive identifiers. Whitespace between tokens is free.

    Returns
    -------
    Rule
        With ``text`` the stripped input.

    Raises
    ------
    FuzzyConfigError
        On a syntax error; the message gives the 1-based column, what was expected and what was
        found, for example ``"column 11: expected 'is', found 'N' in rule 'if e_dot N then ...'"``.

    Examples
    --------
    >>> parse_rule("IF e is N AND e_dot is Z THEN lam is S").antecedents
    (('e', 'N'), ('e_dot', 'Z'))
    """
    if not isinstance(text, str):
        raise FuzzyConfigError(f"rule must be a string, got {text!r}")
    source = text.strip()
    if not source:
        raise FuzzyConfigError(
            "empty rule (expected 'if <var> is <term> ... then <var> is <term>')"
        )
    tokens = _tokens(source)
    index = 0

    def fail(expected: str) -> FuzzyConfigError:
        if index < len(tokens):
            token, column, _ = tokens[index]
            found = f"{token!r}"
        else:
            column, found = len(source) + 1, "end of rule"
        return FuzzyConfigError(
            f"column {column}: expected {expected}, found {found} in rule {source!r}"
        )

    def keyword(word: str) -> bool:
        return index < len(tokens) and tokens[index][2] and tokens[index][0].lower() == word

    def expect_keyword(word: str) -> None:
        nonlocal index
        if not keyword(word):
            raise fail(f"{word!r}")
        index += 1

    def expect_name(what: str) -> str:
        nonlocal index
        if index >= len(tokens) or not tokens[index][2]:
            raise fail(what)
        token = tokens[index][0]
        if token.lower() in RESERVED_WORDS:
            raise fail(what + " (keywords if/and/then/is cannot be names)")
        index += 1
        return token

    def clause(role: str) -> tuple[str, str]:
        variable = expect_name(f"{role} variable name")
        expect_keyword("is")
        term = expect_name(f"term name of {variable!r}")
        return (variable, term)

    expect_keyword("if")
    antecedents = [clause("an input")]
    while keyword("and"):
        index += 1
        antecedents.append(clause("an input"))
    if not keyword("then"):
        raise fail("'and' or 'then'")
    index += 1
    consequent = clause("the output")
    if index < len(tokens):
        raise fail("end of rule")
    return Rule(tuple(antecedents), consequent, source)
