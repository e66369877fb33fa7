"""Reading an instruction with the declarative grammar: words -> readings -> frames.

:func:`readings` feeds the lexicon's tokens to Lark's Earley parser (english.lark) and
returns every reading of the instruction as a list of clause frames (each built by
english/actions.py). Earley keeps all parses of an ambiguous sentence; a few readings that
differ only in how separators group are common and harmless. :func:`read_program` builds a
task program from each reading and refuses the instruction, naming the readings, when they
do not all lead to the same program (then to the same plan).
"""

from __future__ import annotations

from collections.abc import Iterator
from functools import cache
from itertools import islice
from pathlib import Path

from lark import Lark, Token, Tree
from lark.common import LexerConf
from lark.exceptions import LarkError, UnexpectedInput
from lark.lexer import Lexer

from langrobot.errors import PlanningError
from langrobot.planning.english.actions import Actions
from langrobot.planning.frames import Clause
from langrobot.planning.lexicon import Kind
from langrobot.planning.lexicon import Token as Word

GRAMMAR_FILE = Path(__file__).with_name("english.lark")
"""The grammar, one file a person reads top to bottom."""

MAX_READINGS = 16
"""How many readings of one instruction are built and compared at most."""

_CLASS_TERMINALS = {
    Kind.COLOR: "COLOR",
    Kind.NUMBER: "NUMBER",
    Kind.ZONE: "ZONE",
    Kind.ORDINAL: "ORDINAL",
}


class NotInGrammar(PlanningError):
    """No reading of the grammar accounts for the words (``at`` is where it got stuck)."""

    def __init__(self, message: str, at: int | None) -> None:
        super().__init__(message)
        self.at = at


class _WordLexer(Lexer):
    """The lexicon's tokens as Lark terminals: a word the grammar names literally (its text,
    else its lemma) is that terminal; colours, numbers, zones and ordinals are their class."""

    def __init__(self, conf: LexerConf) -> None:
        self.literals = {t.pattern.value: t.name for t in conf.terminals if t.pattern.type == "str"}

    def lex(self, data: list[Word]) -> Iterator[Token]:  # type: ignore[override]
        for pos, word in enumerate(data):
            name = self.literals.get(word.text)
            if name is None and isinstance(word.value, str):
                name = self.literals.get(word.value)
            if name is None:
                name = _CLASS_TERMINALS.get(word.kind)
            if name is None:
                raise NotInGrammar(f"the grammar has no use for the word {word.text!r}", pos)
            value = word.value.value if word.kind == Kind.COLOR else word.text  # type: ignore[union-attr]
            yield Token(name, value, start_pos=pos, end_pos=pos + 1)


@cache
def parser() -> Lark:
    """The Earley parser for english.lark (built once)."""
    return Lark(
        GRAMMAR_FILE.read_text(encoding="utf-8"),
        parser="earley",
        lexer=_WordLexer,
        ambiguity="explicit",
        propagate_positions=True,
    )


def _expand(tree: Tree | Token) -> Iterator[Tree | Token]:
    """Every tree an explicit-ambiguity tree stands for (lazily, first choices first)."""
    if not isinstance(tree, Tree):
        yield tree
        return
    if tree.data == "_ambig":
        for option in tree.children:
            yield from _expand(option)
        return

    def product(children: list) -> Iterator[list]:
        if not children:
            yield []
            return
        for head in _expand(children[0]):
            for rest in product(children[1:]):
                yield [head, *rest]

    for kids in product(list(tree.children)):
        yield Tree(tree.data, kids, tree.meta)


def readings(words: list[Word]) -> list[list[Clause]]:
    """Every reading (up to :data:`MAX_READINGS`) of the instruction's words, as frames.

    Raises :class:`NotInGrammar` when no rule accounts for the words, and a
    :class:`PlanningError` when every reading breaks a rule's own check (the first one's)."""
    content = [w for w in words if w.kind != Kind.FILLER]
    texts = [w.text for w in content]
    try:
        tree = parser().parse(content)  # type: ignore[arg-type]
    except UnexpectedInput as exc:
        at = getattr(exc, "pos_in_stream", None)
        token = getattr(exc, "token", None)
        if token is not None and getattr(token, "start_pos", None) is not None:
            at = token.start_pos
        raise NotInGrammar("no rule of the grammar accounts for these words", at) from None
    except LarkError as exc:
        raise NotInGrammar(str(exc), None) from None
    out: list[list[Clause]] = []
    first_error: PlanningError | None = None
    for one in islice(_expand(tree), MAX_READINGS):
        try:
            out.append(Actions(texts).transform(one))
        except PlanningError as exc:
            first_error = first_error or exc
        except LarkError as exc:  # an action raised inside the transformer
            inner = getattr(exc, "orig_exc", None)
            if isinstance(inner, PlanningError):
                first_error = first_error or inner
            else:
                raise
    if not out:
        assert first_error is not None
        raise first_error
    return out
