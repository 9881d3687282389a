"""Textual rules: grammar, round trip and syntax errors."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzysmc.fuzzy import FuzzyConfigError, Rule, parse_rule


def test_parse_two_antecedents() -> None:
    rule = parse_rule("if e is N and e_dot is Z then lam is S")
    assert rule.antecedents == (("e", "N"), ("e_dot", "Z"))
    assert rule.consequent == ("lam", "S")
    assert rule.text == "if e is N and e_dot is Z then lam is S"
    assert rule.variables == ("e", "e_dot")


def test_keywords_case_insensitive_identifiers_case_sensitive_whitespace_free() -> None:
    rule = parse_rule("  IF\te Is n\n AnD   E_dot IS Z   THEN lam iS vs ")
    assert rule.antecedents == (("e", "n"), ("E_dot", "Z"))
    assert rule.consequent == ("lam", "vs")
    assert rule.text == "IF\te Is n\n AnD   E_dot IS Z   THEN lam iS vs"


def test_one_antecedent_is_a_dont_care_on_the_others() -> None:
    assert parse_rule("if s is P then k is L").antecedents == (("s", "P"),)


def test_rule_equality_ignores_spelling_and_render_round_trips() -> None:
    a = parse_rule("if e is N and e_dot is Z then lam is S")
    b = parse_rule("IF e IS N AND e_dot IS Z THEN lam IS S")
    assert a == b and hash(a) == hash(b)
    c = Rule((("e", "N"), ("e_dot", "Z")), ("lam", "S"))
    assert c == a and c.text == a.render() == str(c)
    assert parse_rule(c.render()) == c


names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,6}", fullmatch=True).filter(
    lambda s: s.lower() not in {"if", "and", "then", "is"}
)


@settings(deadline=None, max_examples=50)
@given(
    antecedents=st.lists(st.tuples(names, names), min_size=1, max_size=4),
    consequent=st.tuples(names, names),
)
def test_render_parse_round_trip(antecedents, consequent) -> None:
    rule = Rule(tuple(antecedents), consequent)
    assert parse_rule(rule.text) == rule


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty rule"),
        ("   ", "empty rule"),
        ("e is N then lam is S", "column 1: expected 'if', found 'e'"),
        ("if e N then lam is S", "column 6: expected 'is', found 'N'"),
        ("if e is N then lam is", "column 22: expected term name of 'lam', found end of rule"),
        ("if e is N", "column 10: expected 'and' or 'then', found end of rule"),
        (
            "if e is N or e_dot is Z then lam is S",
            "column 11: expected 'and' or 'then', found 'or'",
        ),
        ("if e is N and then lam is S", "column 15: expected an input variable name"),
        ("if e is then then lam is S", "expected term name of 'e' (keywords if/and/then/is"),
        ("if e is N then lam is S extra", "column 25: expected end of rule, found 'extra'"),
        ("if e-dot is N then lam is S", "column 5: expected 'is', found '-'"),
        ("if e is N then lam is S.", "column 24: expected end of rule, found '.'"),
        ("if 1e is N then lam is S", "column 4: expected an input variable name, found '1'"),
    ],
)
def test_syntax_errors_name_position_and_expectation(text: str, message: str) -> None:
    with pytest.raises(FuzzyConfigError) as info:
        parse_rule(text)
    assert message in str(info.value)


def test_syntax_error_quotes_the_rule() -> None:
    with pytest.raises(FuzzyConfigError, match=r"in rule 'if e N then lam is S'"):
        parse_rule("if e N then lam is S")


def test_non_string_and_invalid_rule_objects() -> None:
    with pytest.raises(FuzzyConfigError, match="rule must be a string"):
        parse_rule(3)  # type: ignore[arg-type]
    with pytest.raises(FuzzyConfigError, match="rule without antecedent"):
        Rule((), ("lam", "S"))
    with pytest.raises(FuzzyConfigError, match="rule term name 'X Y' is not an identifier"):
        Rule((("e", "X Y"),), ("lam", "S"))
