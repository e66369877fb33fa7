"""The grammar files' notation (see :mod:`langrobot.planning.peg.engine`), parsed with
lark into the engine's syntax tree. Imported only when a file is parsed: a planner whose
files' trees come from the cache (:mod:`~langrobot.planning.peg.syntax_cache`) never
loads lark."""

from __future__ import annotations

from functools import cache
from typing import Any

from lark import Lark, Token, Transformer, v_args

from langrobot.planning.peg.tree import (
    GrammarFileError,
    _Alt,
    _Bind,
    _Choice,
    _Class,
    _Give,
    _Guard,
    _Phrase,
    _Readings,
    _Ref,
    _Reread,
    _Unary,
    _Words,
)

_META = r"""
start: rule*
rule: RULENAME params? "=" choice
params: "(" NAME ("," NAME)* ")"
choice: "|"? alt ("|" alt)*
alt: item+ action? label?
action: "->" CALLNAME "(" NAME ("," NAME)* ")"
      | "->" NAME
label: "@" WORDS
?item: NAME "=" prefix -> bind
     | "^" prefix -> give
     | prefix
?prefix: "!" postfix -> not_
       | "&" postfix -> and_
       | "@" NAME postfix -> reread
       | postfix
?postfix: atom "*~" -> ystar
        | atom "+~" -> yplus
        | atom "*" -> star
        | atom "+" -> plus
        | atom
?atom: WORDS -> words
     | "<" NAME "=" NAME ">" -> guard_eq
     | "<" NAME "!=" NAME ">" -> guard_ne
     | "<" NAME "=" "@" NAME ">" -> guard_in
     | "<" NAME "!=" "@" NAME ">" -> guard_not_in
     | "[" choice "]" -> optional
     | "(" choice ")"
     | "{" choice "}" -> readings
     | CLASS "(" LEMMAS ")" -> lemma_class
     | CLASS -> word_class
     | "$" CALLNAME "(" NAME ")" -> phrase
     | "$" NAME -> phrase
     | CALLNAME "(" NAME ("," NAME)* ")" -> call
     | NAME -> ref
RULENAME.2: /^[a-z_][a-z0-9_]*(?=[ \t]*=|\()/m
CALLNAME.1: /[a-z_][a-z0-9_]*(?=\()/
WORDS: /"[^"\n]+"/
CLASS: /[A-Z][A-Z_]+/
LEMMAS: /@[a-z_]+(?=\))|[a-z_]+(\|[a-z_]+)*(?=\))/
NAME: /[a-z_][a-z0-9_]*/
COMMENT: /#[^\n]*/
%import common.WS
%ignore WS
%ignore COMMENT
"""


@v_args(inline=True)
class _Tree(Transformer):
    def start(self, *rules: Any) -> list[tuple[str, tuple[str, ...], _Choice, int]]:
        return list(rules)

    def rule(self, name: Token, *rest: Any) -> tuple[str, tuple[str, ...], _Choice, int]:
        params: tuple[str, ...] = rest[0] if len(rest) == 2 else ()
        return str(name), params, rest[-1], name.line or 0

    def params(self, *names: Token) -> tuple[str, ...]:
        return tuple(str(n) for n in names)

    def call(self, name: Token, *args: Token) -> _Ref:
        return _Ref(str(name), tuple(str(a) for a in args))

    def choice(self, *alts: _Alt) -> _Choice:
        return _Choice(tuple(alts))

    def alt(self, *parts: Any) -> _Alt:
        label = None
        if parts and isinstance(parts[-1], tuple) and parts[-1][0] == "label":
            label = parts[-1][1]
            parts = parts[:-1]
        action = None
        if parts and isinstance(parts[-1], tuple) and parts[-1][0] == "action":
            action = parts[-1][1:]
            parts = parts[:-1]
        name, args = (action[0], action[1]) if action else (None, ())
        return _Alt(tuple(parts), name, args, label)

    def label(self, text: Token) -> tuple[str, str]:
        return ("label", str(text)[1:-1])

    def readings(self, choice: _Choice) -> _Readings:
        return _Readings(choice)

    def action(self, name: Token, *args: Token) -> tuple[str, str, tuple[str, ...]]:
        return ("action", str(name), tuple(str(a) for a in args))

    def bind(self, name: Token, inner: Any) -> _Bind:
        return _Bind(str(name), inner)

    def give(self, inner: Any) -> _Give:
        return _Give(inner)

    def not_(self, inner: Any) -> _Unary:
        return _Unary("not", inner)

    def and_(self, inner: Any) -> _Unary:
        return _Unary("and", inner)

    def reread(self, mark: Token, inner: Any) -> _Reread:
        return _Reread(str(mark), inner)

    def star(self, inner: Any) -> _Unary:
        return _Unary("star", inner)

    def plus(self, inner: Any) -> _Unary:
        return _Unary("plus", inner)

    def ystar(self, inner: Any) -> _Unary:
        return _Unary("ystar", inner)

    def yplus(self, inner: Any) -> _Unary:
        return _Unary("yplus", inner)

    def guard_eq(self, left: Token, right: Token) -> _Guard:
        return _Guard(str(left), str(right), True)

    def guard_ne(self, left: Token, right: Token) -> _Guard:
        return _Guard(str(left), str(right), False)

    def guard_in(self, left: Token, right: Token) -> _Guard:
        return _Guard(str(left), f"@{right}", True)

    def guard_not_in(self, left: Token, right: Token) -> _Guard:
        return _Guard(str(left), f"@{right}", False)

    def optional(self, inner: _Choice) -> _Unary:
        return _Unary("optional", inner)

    def words(self, tok: Token) -> _Words:
        return _Words(tuple(str(tok)[1:-1].split("|")))

    def lemma_class(self, kind: Token, lemmas: Token) -> _Class:
        return _Class(str(kind), tuple(str(lemmas).split("|")))

    def word_class(self, kind: Token) -> _Class:
        return _Class(str(kind))

    def phrase(self, name: Token, arg: Token | None = None) -> _Phrase:
        return _Phrase(str(name), str(arg) if arg is not None else None)

    def ref(self, name: Token) -> _Ref:
        return _Ref(str(name))


@cache
def _meta() -> Lark:
    return Lark(_META, parser="lalr", maybe_placeholders=False)


def parse(name: str, text: str) -> list[tuple[str, tuple[str, ...], _Choice, int]]:
    """One file's rules: (name, alternatives, line) each; a syntax error is a
    :class:`GrammarFileError` saying where."""
    try:
        return _Tree().transform(_meta().parse(text))
    except Exception as exc:  # lark's errors say where
        raise GrammarFileError(f"{name}: {exc}") from exc
