"""Hypothesis strategies for random syntax trees of the rule language."""

from __future__ import annotations

from hypothesis import strategies as st

from nudge_dsl import ast

RESERVED = {
    "env", "type", "valuation", "action", "option", "over", "until", "within", "with", "not",
    "true", "false",
}  # fmt: skip

names = st.from_regex(r"[a-z][a-z0-9_]{0,6}", fullmatch=True).filter(lambda n: n not in RESERVED)
variables = st.from_regex(r"[A-Z_][A-Za-z0-9_]{0,4}", fullmatch=True).map(ast.Variable)
constants = st.one_of(names, st.from_regex(r"[0-9]{1,3}", fullmatch=True)).map(ast.Constant)
terms = st.one_of(variables, constants)
atoms = st.builds(ast.Atom, names, st.lists(terms, max_size=3).map(tuple))
literals = st.builds(ast.Literal, atoms, st.booleans())
weights = st.one_of(
    st.none(), st.floats(min_value=0, max_value=1, allow_nan=False, allow_infinity=False)
)
rules = st.builds(ast.Rule, atoms, st.lists(literals, max_size=4).map(tuple), weights)
signatures = st.builds(ast.Signature, names, st.lists(names.map(ast.Name), max_size=3).map(tuple))
LINE_BREAKS = "\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"  # splitlines() would split on these
strings = st.text(
    st.characters(blacklist_categories=["Cs"], blacklist_characters=LINE_BREAKS), max_size=12
)
values = st.recursive(
    st.one_of(
        st.integers(min_value=0, max_value=10**6),
        st.floats(min_value=0, max_value=1e6, allow_nan=False, allow_infinity=False),
        st.booleans(),
        strings,
        names.map(ast.Name),
    ),
    lambda inner: st.lists(inner, max_size=3).map(tuple),
    max_leaves=5,
)
keywords = st.lists(st.builds(ast.Keyword, names, values), max_size=3).map(tuple)
declarations = st.one_of(
    st.builds(ast.EnvDecl, names, keywords),
    st.builds(ast.TypeDecl, names, st.lists(constants, max_size=3).map(tuple)),
    st.builds(ast.ValuationDecl, signatures, st.one_of(st.none(), strings)),
    st.builds(ast.ActionDecl, signatures, names.map(ast.Name)),
    st.builds(
        ast.OptionDecl,
        signatures,
        st.lists(names.map(ast.Name), min_size=1, max_size=3).map(tuple),
        keywords,
        goal=st.lists(literals, max_size=3).map(tuple),
        timeout=st.one_of(st.none(), st.integers(min_value=0, max_value=10**4)),
    ),
)
programs = st.builds(ast.Program, st.lists(st.one_of(rules, declarations), max_size=8).map(tuple))
