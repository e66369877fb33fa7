"""The grammar files' notation: its reference, and its own grammar (lark), which reads a
file into the syntax tree the engine (:mod:`langrobot.planning.peg.engine`) compiles.

A grammar file (``planning/english/*.grammar``) is a list of rules, read top to bottom::

    # a comment
    stop_note =
        | VERB(stop) "after" ["the|that|this"] "placement|step"    -> note(stop)
        | VERB(stop) !"after" ["here|there|then"]                   -> note(stop)

A rule starts at the first column with its name and ``=``; its alternatives follow,
each starting with ``|``, and are tried in the order written: the first that matches
wins (a parsing expression grammar). An alternative is a sequence of items:

========================  ===========================================================
``"word"``, ``"a|b"``     one token whose text is one of these words
``VERB(stop|end)``        a verb with one of these lemmas (any inflection)
``VERB(@placing)``        a verb of that class of the lexicon (``verb_classes``)
``VERB``                  any verb of the lexicon (its value: the lemma)
``NOUN(cube)``            a noun with this lemma (cube, cubes, block, blocks ...)
``COLOR`` ``NUMBER``      a token of that word class (its value: a colour, an int ...)
``ORDINAL`` ``ZONE``
``CATEGORY``              a colour category (its value: a ``ColorCategory``)
``WORD``                  a function word or adverb of the lexicon (its value: the lemma)
``ANY``                   any one token (its value: the text)
``EXPR(left_alone)``      one of the lexicon's fixed expressions with that meaning
``name``                  another rule of the file
``name(a, b)``            a rule with parameters, called with these words for them
``$name``, ``$name(arg)`` a test written in Python (the next word's class ...): it
                          consumes nothing, and its None rejects
``[x]``                   optional; ``x*`` any number of times; ``x+`` at least once
``x*~`` ``x+~``           a yielding repetition: as many times as it can, then, while
                          the rest of the alternative (its later items, its action)
                          rejects, one time fewer: the words of the last given back
``( a | b )``             a group of alternatives, first match wins
``!x`` / ``&x``           x must not / must follow (nothing is consumed, and a look
                          that fails is not where the parse got stuck)
``name=x``                the value of x, given to the alternative's action
``@m x``                  a second reading: x read again from the mark ``m`` (a capture
                          of an earlier item whose value is a position); the cursor stays
                          where it was, and the value is x's
``^x``                    the value of x is the alternative's value (no action then;
                          a None value rejects the match, as an action's None does)
``<p=word>`` ``<p!=word>``  the alternative stands only where the rule's parameter ``p``
                          is (is not) called with ``word``; ``<p=@placing>``: with a
                          verb of that class of the lexicon
``{ a @"..." | b @"..." }``  readings: English allows each alternative that matches
========================  ===========================================================

A rule may take parameters, written after its name: ``move_next(verb) = j=move_join
t=$transfer(verb) -> next_item(j, t)``. A call ``move_next(put)`` matches the rule with
each parameter replaced by the word given for it, wherever a word may stand: the argument
of a ``$phrase(arg)``, of another call and of an action. One rule then serves every case
that differs only in such a word (a verb class, a role). A guard ``<p=word>`` (or
``<p!=word>``) keeps an alternative only where the rule is called with (without) that
word for ``p``: a rule that tracks what the words before it were can say so with its
parameters (``adjs(colour, number)`` in ``phrases.grammar``: whether a colour list was
seen, whether a number may come), and each call names the state it goes on in.

A yielding repetition is how the grammar says that a reading may go back: a move's
items ``more=move_next(put)*~`` take every item they can, and where the action finds
that the last is not an item after all (", blue first" after items that all say where
they go), it rejects, and the repetition gives those words back for what follows. An
action never moves the cursor (the engine raises ``ActionMovedCursor``, naming the
action, for one that does): it builds a value or rejects; an action that is tried again
after a yielding repetition gives back gets the same values as the first time (fewer of
the repeated ones), so it must not change them, whether it rejects or accepts: it works
on a copy. A yielding repetition stands in an alternative (captured or not), not inside
another repetition; to go back over an optional part, write the alternative with it and
the one without it (``sort_body`` in ``frames.grammar``). A transfer item's prepositions
stop so before the first that contradicts it (``transfer_places`` in ``phrases.grammar``).

A second reading ``@m x`` reads words again another way: x is read from the mark ``m`` (a
position an earlier item captured, e.g. ``here`` in ``phrases.grammar``) wherever it ends,
and the cursor comes back; as in a look ahead, nothing is consumed and what x fails on is
not where the parse got stuck. Its value is x's, for the action to weigh against the
first reading: a cube phrase that ends with where its cubes lie ("a red cube in the bottom
zone") reads those words again as prepositions (``sel_state``), which after put/place/set
are where the cube goes when nothing else says so (``placed_transfer``).

A readings group ``{ ... }`` is where the grammar accepts the ambiguity of English:
every alternative that matches is a reading, described by its ``@"..."`` label. The
parse takes the first (or the one ``Cursor.choices`` asks for) and records a
:class:`~langrobot.planning.peg.cursor.Fork`, so that the planner can parse the
other readings too, compile them all, and refuse an instruction whose readings lead to
different plans, naming them.

An alternative may end in ``-> action`` or ``-> action(a, b, ...)``: the action (a
Python function of the file's action table) builds the frame. It is called with a
:class:`Match`, then its arguments in the order written: an argument that names a
capture of the alternative is the captured value (None when an optional part was
absent), any other is a constant word. Every capture must be an argument of the
action (or the mark of a second reading): a capture left out is an error when the file
is loaded, so a rule cannot consume words and drop their meaning. An action that returns
None rejects the match (the parser goes on with the next alternative). An alternative
without an action has the value of its only item, or True.

This module is imported only when a file is parsed: a planner whose files' trees come
from the cache (:mod:`~langrobot.planning.peg.syntax_cache`) never loads lark.
"""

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
