"""The grammar files' interpreter: the rules of the offline grammar, written as data, checked
and compiled into matchers over a cursor's tokens (a parsing expression grammar).

The notation of the files, and what each of its items means, is described in
:mod:`langrobot.planning.peg.notation` (the notation's reference).

Only the grammar moves the cursor: an action that moves it, or a ``$phrase`` written in
Python that does, raises ``ActionMovedCursor``. The interpreter works on a
:class:`~langrobot.planning.peg.cursor.Cursor`'s tokens and primitives, and hands itself to
the cursor as its grammar (:attr:`Cursor.grammar`) when a rule starts, so Python can run a
rule by name (:meth:`Cursor.rule`) with no import of the grammar. Files are read and
checked once (names, actions, captures, marks) when loaded.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from langrobot.planning.peg.cursor import Cursor, Fork
from langrobot.planning.peg.nodes import (
    FAIL,
    Node,
    Step,
    _guards_hold,
    _never,
    _nothing,
    _yielding,
    call_action,
    class_node,
    phrase_node,
    reread_node,
    run_steps,
)
from langrobot.planning.peg.syntax_cache import SyntaxCache
from langrobot.planning.peg.tree import (
    GrammarFileError,
    _Alt,
    _Bind,
    _captures,
    _check_marks,
    _Choice,
    _Class,
    _Give,
    _Guard,
    _Phrase,
    _Readings,
    _Ref,
    _Reread,
    _rereads,
    _substitute,
    _Unary,
    _Words,
)
from langrobot.planning.words.lexicon import Token as LexToken

__all__ = ["GrammarFile", "GrammarFileError", "Match", "by_name", "load_grammar"]


@dataclass(frozen=True)
class Match:
    """What an action learns about the words its alternative matched."""

    parser: Cursor
    """The parser (its position is just after the match)."""
    start: int
    """Index of the first token matched."""

    @property
    def text(self) -> str:
        """The words matched, as one string."""
        return self.parser.text_from(self.start)

    @property
    def tokens(self) -> list[LexToken]:
        """The tokens matched."""
        return self.parser.t[self.start : self.parser.i]


# --- the file's syntax tree --------------------------------------------------------------


def _parse(name: str, text: str) -> list[tuple[str, tuple[str, ...], _Choice, int]]:
    """One file's rules: (name, alternatives, line) each. The notation's parser (lark)
    is loaded only when a file has to be parsed: not when its trees come from the cache."""
    from langrobot.planning.peg.notation import parse

    return parse(name, text)


# --- compiling ---------------------------------------------------------------------------


class GrammarFile:
    """The rules of one grammar file, compiled; :meth:`run` matches one of them."""

    def __init__(
        self,
        sources: Sequence[tuple[str, str]],
        actions: Mapping[str, Callable[..., Any]],
        phrases: Mapping[str, Callable[..., Any]],
        *,
        cache: SyntaxCache | None = None,
    ) -> None:
        """``sources``: (file name, text) pairs, read as one grammar (a rule of one file
        may use the rules of the others); ``cache`` keeps their parse between processes."""
        self.name = " + ".join(name for name, _ in sources)
        self._actions = actions
        self._phrases = phrases
        self._source: dict[str, tuple[tuple[str, ...], _Choice, str]] = {}
        trees = cache.get(sources) if cache is not None else None
        if trees is None:
            trees = [(name, _parse(name, text)) for name, text in sources]
            if cache is not None:
                cache.put(sources, trees)
        for name, rules in trees:
            for rule, params, choice, line in rules:
                if rule in self._source:
                    raise GrammarFileError(
                        f"{name}:{line}: rule {rule!r} is already defined ({self._source[rule][2]})"
                    )
                self._source[rule] = (params, choice, f"{name}:{line}")
        self._rules: dict[str, Node] = {}
        self._compiling: set[str] = set()
        self._groups: list[str] = []
        for rule, (params, choice, where) in self._source.items():
            if not params:  # a rule with parameters is compiled for each use (_specialise)
                self._rules[rule] = self._choice(choice, f"{where} ({rule})", top=True)

    @property
    def rules(self) -> tuple[str, ...]:
        """The rule names, in the order of the file."""
        return tuple(self._source)

    def _specialise(self, name: str, args: tuple[str, ...], where: str) -> str:
        """The key of rule ``name`` compiled with ``args`` for its parameters (compiled
        once, when first referenced)."""
        params, choice, at = self._source[name]
        if len(args) != len(params):
            raise GrammarFileError(
                f"{where}: rule {name!r} takes ({', '.join(params)}), not ({', '.join(args)})"
            )
        if not params:
            return name
        key = f"{name}({', '.join(args)})"
        if key not in self._rules and key not in self._compiling:
            captured = {n for alt in choice.alts for it in alt.items for n in _captures(it)}
            clash = sorted(captured & set(params))
            if clash:
                raise GrammarFileError(
                    f"{at} ({name}): {', '.join(clash)} is both a parameter and a capture"
                )
            self._compiling.add(key)
            body = _substitute(choice, dict(zip(params, args, strict=True)))
            self._rules[key] = self._choice(body, f"{at} ({key})", top=True)
            self._compiling.discard(key)
        return key

    def run(self, rule: str, parser: Cursor) -> Any:
        """Match ``rule`` at the parser's position: its value, or None (position kept)."""
        node = self._rules[rule]
        if parser.grammar is None:
            parser.grammar = self
        start = parser.i
        value = node(parser, {})
        if value is FAIL:
            parser.i = start
            return None
        return value

    # --- node builders ---------------------------------------------------------------

    def _choice(self, choice: _Choice, where: str, top: bool = False) -> Node:
        alts = [self._alt(alt, where, top) for alt in choice.alts if _guards_hold(alt, where)]
        if len(alts) == 1:
            return alts[0]

        def first_match(p: Cursor, caps: dict[str, Any]) -> Any:
            for alt in alts:
                value = alt(p, caps)
                if value is not FAIL:
                    return value
            return FAIL

        return first_match

    def _alt(self, alt: _Alt, where: str, top: bool) -> Node:
        if top:
            _check_marks(alt, where)
        if any(isinstance(it, _Give) for it in alt.items):
            return self._give(alt, where)
        if any(_yielding(it) is not None for it in alt.items):
            return self._yielding_alt(alt, where, top)
        items = [self._item(it, where) for it in alt.items]
        names = [n for it in alt.items for n in _captures(it)]
        if alt.action is None:
            if top and names:
                raise GrammarFileError(
                    f"{where}: captures {', '.join(names)} but has no action to take them"
                )

            single = len(items) == 1

            def sequence(p: Cursor, caps: dict[str, Any]) -> Any:
                start = p.i
                scope = dict(caps) if names else caps
                value: Any = True
                for item in items:
                    value = item(p, scope)
                    if value is FAIL:
                        p.i = start
                        return FAIL
                if names:
                    caps.update(scope)
                return value if single else True

            return sequence
        action = self._checked_action(alt, names, where)
        captured = frozenset(names)
        args = tuple((a in captured, a) for a in alt.args)

        def act(p: Cursor, caps: dict[str, Any]) -> Any:
            start = p.i
            scope: dict[str, Any] = dict.fromkeys(names)
            for item in items:
                if item(p, scope) is FAIL:
                    p.i = start
                    return FAIL
            value = call_action(
                action, where, p, [Match(p, start), *(scope[a] if c else a for c, a in args)]
            )
            if value is None:
                p.note()
                p.i = start
                return FAIL
            return value

        return act

    def _checked_action(self, alt: _Alt, names: list[str], where: str) -> Callable[..., Any]:
        """The alternative's action, checked at load time: it exists, it takes every
        captured value, and its signature binds the alternative's arguments."""
        action = self._actions.get(alt.action)
        if action is None:
            raise GrammarFileError(
                f"{where}: unknown action {alt.action!r}; the actions are "
                + ", ".join(sorted(self._actions))
            )
        marks = {r.mark for it in alt.items for r in _rereads(it)}  # used by @m x
        missing = [n for n in names if n not in alt.args and n not in marks]
        if missing:
            raise GrammarFileError(
                f"{where}: the action {alt.action!r} does not take the capture(s) "
                f"{', '.join(missing)}: every captured value must be used"
            )
        try:
            inspect.signature(action).bind(None, *alt.args)
        except TypeError as exc:
            raise GrammarFileError(
                f"{where}: the action {alt.action!r} cannot take ({', '.join(alt.args)}): {exc}"
            ) from exc
        return action

    def _yielding_alt(self, alt: _Alt, where: str, top: bool) -> Node:
        """An alternative with a yielding repetition (``x*~``): the rest of the alternative
        is tried after each number of repetitions, the most first."""
        names = [n for it in alt.items for n in _captures(it)]
        if alt.action is None:
            if top and names:
                raise GrammarFileError(
                    f"{where}: captures {', '.join(names)} but has no action to take them"
                )
            action = None
        else:
            action = self._checked_action(alt, names, where)
        captured = frozenset(names)
        args = tuple((a in captured, a) for a in alt.args)
        steps: list[Step] = []
        for it in alt.items:
            got = _yielding(it)
            if got is None:
                steps.append((self._item(it, where), None))
            else:
                inner, at_least, name = got
                steps.append((_never, (self._item(inner, where), at_least, name)))
        single = len(steps) == 1

        def finish(p: Cursor, scope: dict[str, Any], start: int, value: Any) -> Any:
            if action is None:
                return value if single else True
            got = call_action(
                action, where, p, [Match(p, start), *(scope[a] if c else a for c, a in args)]
            )
            if got is None:
                p.note()
                return FAIL
            return got

        def yielding(p: Cursor, caps: dict[str, Any]) -> Any:
            start = p.i
            scope: dict[str, Any] = dict.fromkeys(names) if action is not None else dict(caps)
            value = run_steps(steps, finish, p, scope, start)
            if value is FAIL:
                p.i = start
                return FAIL
            if action is None and names:
                caps.update(scope)
            return value

        return yielding

    def _give(self, alt: _Alt, where: str) -> Node:
        """An alternative with a ``^item``: the value of that item (None rejects the match,
        as an action's None does)."""
        given = [k for k, it in enumerate(alt.items) if isinstance(it, _Give)]
        if len(given) > 1:
            raise GrammarFileError(f"{where}: an alternative gives one ^item, not {len(given)}")
        if alt.action is not None:
            raise GrammarFileError(
                f"{where}: an alternative gives its ^item or has an action ({alt.action!r}), "
                "not both"
            )
        names = [n for it in alt.items for n in _captures(it)]
        if names:
            raise GrammarFileError(
                f"{where}: captures {', '.join(names)} but gives its ^item: the captured "
                "value(s) would be dropped"
            )
        items = [self._item(it.inner if isinstance(it, _Give) else it, where) for it in alt.items]
        k = given[0]

        def give(p: Cursor, caps: dict[str, Any]) -> Any:
            start = p.i
            scope: dict[str, Any] = {}
            value: Any = None
            for j, item in enumerate(items):
                got = item(p, scope)
                if got is FAIL:
                    p.i = start
                    return FAIL
                if j == k:
                    value = got
            if value is None:
                p.note()
                p.i = start
                return FAIL
            return value

        return give

    def _item(self, item: Any, where: str) -> Node:  # noqa: C901 - one case per item kind
        if isinstance(item, _Words):
            words = item.words

            def word(p: Cursor, caps: dict[str, Any]) -> Any:
                tok = p.take(*words)
                return FAIL if tok is None else tok.text

            return word
        if isinstance(item, _Guard):  # decided when compiled (_guards_hold): matches nothing
            return _nothing
        if isinstance(item, _Class):
            return class_node(item, where)
        if isinstance(item, _Ref):
            if item.name not in self._source:
                raise GrammarFileError(f"{where}: no rule {item.name!r} in {self.name}")
            key = self._specialise(item.name, item.args, where)
            rules = self._rules

            def ref(p: Cursor, caps: dict[str, Any]) -> Any:
                return rules[key](p, {})

            return ref
        if isinstance(item, _Phrase):
            method = self._phrases.get(item.name)
            if method is None:
                raise GrammarFileError(
                    f"{where}: unknown phrase ${item.name}; the phrases are "
                    + ", ".join(f"${n}" for n in sorted(self._phrases))
                )
            return phrase_node(method, () if item.arg is None else (item.arg,), where)
        if isinstance(item, _Reread):
            return reread_node(item.mark, self._item(item.inner, where), where)
        if isinstance(item, _Bind):
            inner = self._item(item.inner, where)
            key = item.name

            def bind(p: Cursor, caps: dict[str, Any]) -> Any:
                value = inner(p, caps)
                if value is not FAIL:
                    caps[key] = value
                return value

            return bind
        if isinstance(item, _Choice):
            return self._choice(item, where)
        if isinstance(item, _Unary):
            return self._unary(item, where)
        if isinstance(item, _Readings):
            return self._readings(item.choice, where)
        raise GrammarFileError(f"{where}: cannot read {item!r}")  # pragma: no cover

    def _readings(self, choice: _Choice, where: str) -> Node:
        labels = []
        for k, alt in enumerate(choice.alts, start=1):
            if alt.label is None:
                raise GrammarFileError(
                    f'{where}: reading {k} of a readings group has no @"..." label '
                    "saying what it takes the words to mean"
                )
            labels.append(alt.label)
        alts = [self._alt(alt, where, top=False) for alt in choice.alts]
        group = f"{where}#{len(self._groups)}"
        self._groups.append(group)

        def readings(p: Cursor, caps: dict[str, Any]) -> Any:
            start = p.i
            matched: list[tuple[int, int, Any, dict[str, Any]]] = []
            for k, alt in enumerate(alts):
                scope = dict(caps)
                value = alt(p, scope)
                if value is not FAIL:
                    matched.append((k, p.i, value, scope))
                p.i = start
            if not matched:
                return FAIL
            key = f"{group}@{start}"
            want = p.choices.get(key)
            k, end, value, scope = next((m for m in matched if m[0] == want), matched[0])
            if len(matched) > 1:
                said = tuple(
                    (j, f"'{' '.join(t.text for t in p.t[start:stop])}' {labels[j]}")
                    for j, stop, _, _ in matched
                )
                p.forks.append(Fork(key, k, said))
            p.i = end
            caps.update(scope)
            return value

        return readings

    def _unary(self, item: _Unary, where: str) -> Node:
        inner = self._item(item.inner, where)
        op = item.op
        if op == "optional":

            def optional(p: Cursor, caps: dict[str, Any]) -> Any:
                value = inner(p, caps)
                return None if value is FAIL else value

            return optional
        if op in ("ystar", "yplus"):
            raise GrammarFileError(
                f"{where}: a yielding repetition (x*~, x+~) stands in an alternative's "
                "sequence, not inside another item"
            )
        if op in ("star", "plus"):
            at_least = 1 if op == "plus" else 0

            def repeat(p: Cursor, caps: dict[str, Any]) -> Any:
                values: list[Any] = []
                while True:
                    before = p.i
                    value = inner(p, caps)
                    if value is FAIL or p.i == before:
                        break
                    values.append(value)
                return values if len(values) >= at_least else FAIL

            return repeat
        want = op == "and"

        def lookahead(p: Cursor, caps: dict[str, Any]) -> Any:
            # a look ahead, like Cursor.at: it neither moves nor counts as a word
            # the parse reached (where a refusal says it got stuck)
            start, stuck = p.i, p.stuck
            matched = inner(p, {}) is not FAIL
            p.i, p.stuck = start, stuck
            return True if matched == want else FAIL

        return lookahead


def by_name(*functions: Callable[..., Any]) -> dict[str, Callable[..., Any]]:
    """An action (or phrase) table: each function under its own name, as the grammar
    files call it."""
    return {fn.__name__: fn for fn in functions}


def load_grammar(
    directory: Path,
    filenames: Sequence[str],
    actions: Mapping[str, Callable[..., Any]],
    phrases: Mapping[str, Callable[..., Any]],
    *,
    cache: SyntaxCache | None | Literal["env"] = "env",
) -> GrammarFile:
    """Read and compile ``directory/<filename>`` for each name, as one grammar; the
    files' parse comes from ``cache`` when it has them (by default the user's cache
    folder, :func:`~langrobot.planning.peg.syntax_cache.default_folder`)."""
    sources = [(name, (directory / name).read_text(encoding="utf-8")) for name in filenames]
    if cache == "env":
        here = Path(__file__).parent  # the code that makes the trees is part of their key
        code = b"".join(
            (here / f).read_bytes() for f in ("engine.py", "nodes.py", "notation.py", "tree.py")
        )
        cache = SyntaxCache.from_env(code)
    return GrammarFile(sources, actions, phrases, cache=cache)
