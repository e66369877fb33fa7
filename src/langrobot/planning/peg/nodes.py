"""The engine's compiled nodes that need no grammar: what a node returns when it fails,
the run of an alternative's items with a yielding repetition (``x*~``) among them, a
second reading from a mark (``@m x``), guards, the calls of actions and of phrases written
in Python (neither may move the cursor), and the word-class items (see
:mod:`langrobot.planning.peg.notation` for the notation)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from langrobot.planning.peg.cursor import Cursor
from langrobot.planning.peg.tree import GrammarFileError, _Alt, _Bind, _Class, _Guard, _Unary
from langrobot.planning.words.lexicon import VERB_CLASSES, Kind

FAIL: Any = object()
"""What a node returns when it does not match (None is a legitimate value)."""

Node = Callable[[Cursor, dict[str, Any]], Any]
"""A compiled item: matches at the parser's position, binds captures, returns a value or
FAIL (and then leaves the position where it was)."""

Step = tuple[Node, tuple[Node, int, str | None] | None]
"""One item of an alternative: its node, or (for a yielding repetition) the repeated
node, the least number of times and the capture name."""

Finish = Callable[[Cursor, dict[str, Any], int, Any], Any]
"""What ends an alternative once its items matched (its action): a value or FAIL."""


def run_steps(
    steps: list[Step], finish: Finish, p: Cursor, scope: dict[str, Any], start: int
) -> Any:
    """Match the items in turn, then ``finish``; after a yielding repetition, the items
    that follow (and ``finish``) are tried after each number of repetitions, the most
    first. The position is wherever the last try left it (the caller rewinds on FAIL)."""
    return _run(steps, finish, p, scope, start, 0, True)


def _run(
    steps: list[Step],
    finish: Finish,
    p: Cursor,
    scope: dict[str, Any],
    start: int,
    k: int,
    value: Any,
) -> Any:
    while k < len(steps):
        node, rep = steps[k]
        if rep is None:
            value = node(p, scope)
            if value is FAIL:
                return FAIL
            k += 1
            continue
        inner, at_least, name = rep
        marks, values = [p.i], []
        while True:
            before = p.i
            got = inner(p, scope)
            if got is FAIL or p.i == before:
                break
            values.append(got)
            marks.append(p.i)
        for n in range(len(values), at_least - 1, -1):
            p.i = marks[n]
            if name is not None:
                scope[name] = values[:n]
            out = _run(steps, finish, p, scope, start, k + 1, values[:n])
            if out is not FAIL:
                return out
        return FAIL
    return finish(p, scope, start, value)


class ActionMovedCursor(RuntimeError):
    """An action or a phrase written in Python changed the parser's position: actions
    build a value or reject, phrases test the words (they consume none), and a reading
    that goes back says so in the grammar (``x*~``, ``@m x``)."""


def call_action(action: Callable[..., Any], where: str, p: Cursor, args: list[Any]) -> Any:
    """Call an alternative's action (its :class:`Match` first in ``args``); it must leave
    the parser's position where the match ended."""
    at = p.i
    value = action(*args)
    if p.i != at:
        raise ActionMovedCursor(
            f"{where}: the action {action.__name__!r} moved the parser from token {at} to "
            f"{p.i}; an action builds a value or rejects (None), and a reading that must go "
            "back says so in the grammar (a yielding repetition x*~, a second reading @m x)"
        )
    return value


def phrase_node(method: Callable[..., Any], args: tuple[str, ...], where: str) -> Node:
    """The node of a ``$phrase``: a test of the words written in Python, called with the
    cursor (and the phrase's argument); None rejects, and it must not move the cursor."""
    name = f"${getattr(method, '__name__', method)}"

    def phrase(p: Cursor, caps: dict[str, Any]) -> Any:
        at = p.i
        value = method(p, *args)
        if p.i != at:
            raise ActionMovedCursor(
                f"{where}: the phrase {name} moved the parser from token {at} to {p.i}; a "
                "phrase written in Python tests the words and consumes none (the grammar "
                "reads them)"
            )
        if value is None:
            p.note()
            return FAIL
        return value

    return phrase


def reread_node(mark: str, inner: Node, where: str) -> Node:
    """The node of ``@m x``: x read from the position the capture ``m`` holds (an int, a
    mark an earlier item of the alternative took); the cursor then stays where it was, and
    like a look ahead, the words x reads are not where the parse got stuck. The value is
    x's (FAIL where x fails or ``m`` holds None)."""

    def reread(p: Cursor, caps: dict[str, Any]) -> Any:
        at = caps.get(mark)
        if at is None:
            return FAIL
        if not isinstance(at, int) or isinstance(at, bool):
            raise GrammarFileError(
                f"{where}: @{mark} reads again from a mark, but {mark} holds {at!r}, not a position"
            )
        here, stuck = p.i, p.stuck
        p.i = at
        value = inner(p, caps)
        p.i, p.stuck = here, stuck
        return value

    return reread


def _guard_holds(guard: _Guard, where: str) -> bool:
    if not guard.right.startswith("@"):
        return (guard.left == guard.right) == guard.equal
    verbs = VERB_CLASSES.get(guard.right[1:])
    if verbs is None:
        raise GrammarFileError(
            f"{where}: unknown verb class {guard.right} in a guard; the lexicon's classes are "
            + ", ".join(f"@{n}" for n in sorted(VERB_CLASSES))
        )
    return (guard.left in verbs) == guard.equal


def _guards_hold(alt: _Alt, where: str) -> bool:
    """Whether every guard ``<p=word>`` (``<p=@class>``) of the alternative holds (its
    rule's parameters already replaced by their arguments); the guards are then left out
    of the sequence."""
    return all(_guard_holds(it, where) for it in alt.items if isinstance(it, _Guard))


def _nothing(p: Cursor, caps: dict[str, Any]) -> Any:
    return True


def _never(p: Cursor, caps: dict[str, Any]) -> Any:  # pragma: no cover - never called
    return FAIL


def _yielding(item: Any) -> tuple[Any, int, str | None] | None:
    """(the repeated item, the least number of times, the capture name) of a yielding
    repetition ``x*~`` / ``name=x+~``; None for any other item."""
    name = None
    if isinstance(item, _Bind):
        name, item = item.name, item.inner
    if isinstance(item, _Unary) and item.op in ("ystar", "yplus"):
        return item.inner, 1 if item.op == "yplus" else 0, name
    return None


_CLASSES = {
    "COLOR": Kind.COLOR,
    "CATEGORY": Kind.COLOR_CATEGORY,
    "NUMBER": Kind.NUMBER,
    "ORDINAL": Kind.ORDINAL,
    "ZONE": Kind.ZONE,
    "WORD": Kind.WORD,
    "VERB": Kind.VERB,
}


def class_node(item: _Class, where: str) -> Node:
    """The node of a word class item: ``VERB(...)``, ``NOUN(...)``, ``EXPR(...)``, ``ANY``,
    ``COLOR`` ..."""
    kind, lemmas = item.kind, item.lemmas
    if kind == "VERB" and len(lemmas) == 1 and lemmas[0].startswith("@"):
        named = VERB_CLASSES.get(lemmas[0][1:])
        if named is None:
            raise GrammarFileError(
                f"{where}: unknown verb class {lemmas[0]}; the lexicon's classes are "
                + ", ".join(f"@{n}" for n in sorted(VERB_CLASSES))
            )
        lemmas = tuple(sorted(named))
    if kind == "VERB" and lemmas:

        def verb(p: Cursor, caps: dict[str, Any]) -> Any:
            got = p.verb(*lemmas)
            return FAIL if got is None else got

        return verb
    if kind == "NOUN" and lemmas:

        def noun(p: Cursor, caps: dict[str, Any]) -> Any:
            tok = p.noun(*lemmas)
            return FAIL if tok is None else tok.text

        return noun
    if kind == "EXPR" and len(lemmas) == 1:
        meaning = lemmas[0]

        def expression(p: Cursor, caps: dict[str, Any]) -> Any:
            return True if p.expression(meaning) else FAIL

        return expression
    if kind == "ANY" and not lemmas:

        def any_token(p: Cursor, caps: dict[str, Any]) -> Any:
            tok = p.peek()
            if tok is None:
                p.note()
                return FAIL
            p.i += 1
            return tok.text

        return any_token
    if kind in _CLASSES and not lemmas:
        want = _CLASSES[kind]

        def of_class(p: Cursor, caps: dict[str, Any]) -> Any:
            tok = p.peek()
            if tok is None or tok.kind != want:
                p.note()
                return FAIL
            p.i += 1
            return int(tok.value) if want in (Kind.NUMBER, Kind.ORDINAL) else tok.value  # type: ignore[call-overload]

        return of_class
    raise GrammarFileError(
        f"{where}: unknown word class {kind}"
        + (f"({'|'.join(lemmas)})" if lemmas else "")
        + "; the classes are VERB(...), NOUN(...), EXPR(...), ANY, "
        + ", ".join(sorted(_CLASSES))
    )
