"""Grammar files (issue 11): the notation, its checks at load time, and the shipped
grammar read as data."""

from __future__ import annotations

import re
import textwrap

import pytest

from langrobot.errors import PlanningError
from langrobot.planning.english.grammar import ENGLISH, FILES, english_grammar
from langrobot.planning.english.phrases import PhraseParser
from langrobot.planning.peg.engine import GrammarFile, GrammarFileError, Match
from langrobot.planning.peg.nodes import ActionMovedCursor
from langrobot.planning.rules import RulesPlanner
from langrobot.planning.understand import parse_clauses_of
from langrobot.planning.words.lexicon import tokenize


def _pair(m: Match, first: object, second: object) -> tuple[object, object]:
    return (first, second)


def _next_is(p: PhraseParser, word: str) -> str | None:
    # a test written in Python: it looks at the next word and consumes nothing
    tok = p.peek()
    return word if tok is not None and tok.text == word else None


def _place(p: PhraseParser, role: str) -> object:
    # a phrase that runs a rule of the English grammar, and so moves the cursor
    return p.rule(f"place_{role}")


def _here(m: Match) -> int:
    return m.start


def _text(m: Match) -> str:
    return m.text


def _reject(m: Match, word: str | None) -> None:
    return None


def _short(m: Match, colors: list[object], tail: object) -> object:
    # accepts at most two colours: a longer list is not this match
    return None if len(colors) > 2 else (tuple(colors), tail)


def _go_back(m: Match) -> str:
    # an action that sets the cursor back by hand, as sort actions once did
    m.parser.i = m.start
    return "back"


ACTIONS = {
    "pair": _pair,
    "text": _text,
    "reject": _reject,
    "short": _short,
    "back": _go_back,
    "here": _here,
}


def grammar(text: str, phrases: dict | None = None) -> GrammarFile:
    return GrammarFile([("test.grammar", textwrap.dedent(text))], ACTIONS, phrases or {})


def run(g: GrammarFile, rule: str, words: str) -> tuple[object, int]:
    # the English grammar is the handle the phrase rules written in Python run theirs by
    parser = PhraseParser(tokenize(words), english_grammar())
    return g.run(rule, parser), parser.i


def test_alternatives_are_tried_in_order_and_the_first_match_wins():
    g = grammar(
        """
        goal =
            | "move" c=COLOR                   -> pair(c, first)
            | "move" c=COLOR "cube"            -> pair(c, second)
        """
    )
    (color, which), end = run(g, "goal", "move red cube")
    assert (color.value, which, end) == ("red", "first", 2)  # the first alternative, not the longer


def test_optional_lookahead_repetition_and_values():
    g = grammar(
        """
        goal = v=VERB(move|put) n=[NUMBER] (","|"and")* !"then" -> pair(v, n)
        count = NUMBER+
        """
    )
    assert run(g, "goal", "moving two , and")[0] == ("move", 2)
    assert run(g, "goal", "put")[0] == ("put", None)
    assert run(g, "goal", "put then") == (None, 0)  # the lookahead refuses; nothing consumed
    assert run(g, "count", "one two three") == ([1, 2, 3], 3)
    assert run(g, "count", "red") == (None, 0)


def test_any_word_and_lookaheads_that_do_not_count_as_reached():
    g = grammar(
        """
        goal = w=WORD a=ANY &(ANY ANY "cube") -> pair(w, a)
        """
    )
    parser = PhraseParser(tokenize("then red blue green"))
    assert g.run("goal", parser) is None
    assert parser.stuck == 0  # a lookahead reads ahead like PhraseParser.at: it reaches nothing
    assert run(g, "goal", "then red blue green cube") == (("then", "red"), 2)


def test_an_alternative_gives_the_value_of_its_marked_item():
    g = grammar(
        """
        goal = ^COLOR "cube" ["and"]
        count = "of" ^[NUMBER] "cubes"
        nested = "the" c=[^COLOR "one"] "cube" -> pair(c, done)
        """
    )
    (color, end) = run(g, "goal", "blue cube")
    assert (color.value, end) == ("blue", 2)
    assert run(g, "goal", "blue") == (None, 0)
    assert run(g, "count", "of three cubes") == (3, 3)
    # a None value rejects the match, as an action's None does: nothing is consumed
    assert run(g, "count", "of cubes") == (None, 0)
    ((inner, _), end) = run(g, "nested", "the red one cube")
    assert (inner.value, end) == ("red", 4)
    assert run(g, "nested", "the cube") == ((None, "done"), 2)


def test_a_rule_with_parameters_serves_each_argument_it_is_called_with():
    g = grammar(
        """
        goal = first=item(to) more=(","  ^item(from))* -> pair(first, more)
        item(word) = w=$next_is(word) ANY c=COLOR -> pair(w, c)
        """,
        {"next_is": _next_is},
    )
    ((first, more), end) = run(g, "goal", "to red , from blue")
    assert first[0] == "to" and first[1].value == "red"
    assert [(w, c.value) for w, c in more] == [("from", "blue")]
    assert end == 5


def test_a_guard_keeps_an_alternative_only_for_the_argument_it_names():
    # one rule tracks what it has seen in its parameter: a second colour is refused
    g = grammar(
        """
        goal = ^colors(no)
        colors(seen) =
            | <seen=no> c=COLOR r=[colors(yes)]     -> pair(c, r)
            | <seen!=no> COLOR "cube"               -> text
        """
    )
    assert run(g, "goal", "red blue cube") == (("red", "blue cube"), 3)
    assert run(g, "goal", "red") == (("red", None), 1)
    # the <seen!=no> alternative does not stand where seen is no
    assert run(g, "goal", "red cube") == (("red", None), 1)


def test_an_action_that_returns_none_rejects_the_match():
    g = grammar(
        """
        goal =
            | w="stop" -> reject(w)
            | "stop"   -> text
        """
    )
    assert run(g, "goal", "stop") == ("stop", 1)


def test_a_yielding_repetition_gives_words_back_while_the_rest_rejects():
    # c=COLOR*~ takes all three colours; the action rejects three, so the repetition gives
    # the last back, and the rest of the alternative ([t=COLOR]) reads it again
    g = grammar("goal = c=COLOR*~ t=[COLOR] -> short(c, t)")
    assert run(g, "goal", "red green blue") == (((("red", "green"), "blue")), 3)
    assert run(g, "goal", "red green") == ((("red", "green"), None), 2)
    # without the construct, the greedy repetition cannot give back: no match at all
    greedy = grammar("goal = c=COLOR* t=[COLOR] -> short(c, t)")
    assert run(greedy, "goal", "red green blue") == (None, 0)
    # the cursor is where the accepted match ends: the words given back stay to be read
    g = grammar("goal = c=COLOR*~ -> short(c, none)")
    assert run(g, "goal", "red green blue") == ((("red", "green"), "none"), 2)
    # at least once: x+~ gives back no further than one repetition
    g = grammar("goal = c=COLOR+~ -> short(c, none)")
    assert run(g, "goal", "blue") == ((("blue",), "none"), 1)


@pytest.mark.parametrize("text", ['goal = "stop" "here" -> back', 'goal = COLOR*~ "here" -> back'])
def test_an_action_that_moves_the_cursor_is_an_error_naming_it(text):
    # every action of the shipped files runs through the same check (the suites run them)
    with pytest.raises(ActionMovedCursor, match=r"test.grammar.*'_go_back' moved the parser"):
        run(grammar(text), "goal", "stop here" if "stop" in text else "red here")


def test_tests_written_in_python_are_called_by_name_and_consume_nothing():
    g = grammar('goal = "to" p=$next_is(the) ANY -> pair(p, dst)', {"next_is": _next_is})
    assert run(g, "goal", "to the red plane") == (("the", "dst"), 2)
    assert run(g, "goal", "to a red plane") == (None, 0)  # its None rejects


def test_a_phrase_written_in_python_that_moves_the_cursor_is_an_error_naming_it():
    # only the grammar reads words: a Python phrase that runs a rule and keeps its words
    # would be a rule the file does not show
    g = grammar('goal = "to" p=$place(dst) -> pair(p, dst)', {"place": _place})
    with pytest.raises(ActionMovedCursor, match=r"test.grammar.*phrase \$_place moved the parser"):
        run(g, "goal", "to the red plane")


def test_a_second_reading_reads_words_again_from_a_mark_and_keeps_the_cursor():
    # e marks where the colour starts; @e reads from there again, here as a colour and a
    # cube, and the cursor stays after "cube"
    g = grammar(
        """
        goal = e=at c=COLOR "cube" r=@e (k=COLOR n="cube" -> pair(k, n)) -> pair(c, r)
        at = &ANY -> here
        """
    )
    (color, (again, noun)), end = run(g, "goal", "red cube")
    assert (color.value, again.value, noun, end) == ("red", "red", "cube", 2)
    # what x reads may go on past the current position: nothing more is consumed
    g = grammar(
        """
        goal = e=at COLOR r=@e (COLOR ^"cube") -> pair(e, r)
        at = &ANY -> here
        """
    )
    assert run(g, "goal", "red cube") == ((0, "cube"), 1)
    # where the second reading fails, the alternative fails; and like a look ahead, the
    # words it reads are not where the parse got stuck
    parser = PhraseParser(tokenize("red blue green"))
    assert g.run("goal", parser) is None and parser.i == 0
    assert parser.stuck == 0


def test_a_second_reading_gives_its_value_to_the_action_to_choose_between_readings():
    # the first reading takes the colour; the second reads the same words as a number of
    # cubes ("two"), and the action keeps whichever it prefers, with no cursor moved (the
    # mark e is used by the second reading: the action need not take it)
    g = grammar(
        """
        goal = e=at w=ANY "cubes" r=[@e (^NUMBER "cubes")] -> pair(w, r)
        at = &ANY -> here
        """
    )
    assert run(g, "goal", "two cubes") == (("two", 2), 2)
    assert run(g, "goal", "red cubes") == (("red", None), 2)


def test_a_second_reading_needs_a_mark_an_earlier_item_captured():
    with pytest.raises(GrammarFileError, match="@e reads again from a mark, but no item"):
        grammar("goal = r=@e COLOR e=ANY -> pair(r, e)")
    g = grammar("goal = e=COLOR r=@e COLOR -> pair(e, r)")  # a colour is no position
    with pytest.raises(GrammarFileError, match="e holds <Color.RED"):
        run(g, "goal", "red")


def test_a_guard_on_a_verb_class_of_the_lexicon():
    g = grammar(
        """
        goal = ^item(put) | ^item(move)
        item(verb) =
            | <verb=@placing> COLOR "cube" w=["in" ANY]              -> pair(verb, w)
            | <verb!=@placing> COLOR "cube"                          -> text
        move_item = ^item(move)
        """
    )
    assert run(g, "goal", "red cube in storage")[0] == ("put", True)
    assert run(g, "move_item", "red cube in storage") == ("red cube", 2)
    with pytest.raises(GrammarFileError, match="unknown verb class @carrying in a guard"):
        grammar('goal = ^item(put)\nitem(verb) = <verb=@carrying> "cube"')


@pytest.mark.parametrize(
    "text, message",
    [
        ('goal = c=COLOR "cube" -> text', "does not take the capture(s) c"),
        ('goal = c=COLOR "cube"', "captures c but has no action"),
        (
            'goal = "cube" -> nowhere',
            "unknown action 'nowhere'; the actions are back, here, pair, reject, short, text",
        ),
        ('goal = "cube" -> pair(a)', "cannot take (a)"),
        ("goal = $nothing -> text", "unknown phrase $nothing"),
        ("goal = COLOUR -> text", "unknown word class COLOUR"),
        ("goal = other -> text", "no rule 'other'"),
        ('goal = "cube"\ngoal = "cubes"', "rule 'goal' is already defined (test.grammar:1)"),
        ('goal = ( "cube" -> text', "test.grammar"),
        ("goal = ^COLOR ^NUMBER", "gives one ^item, not 2"),
        ('goal = ^COLOR "cube" -> text', "gives its ^item or has an action ('text'), not both"),
        ("goal = n=NUMBER ^COLOR", "captures n but gives its ^item"),
        ('goal = item(a, b)\nitem(x) = "cube"', "rule 'item' takes (x), not (a, b)"),
        ('goal = item\nitem(x) = "cube"', "rule 'item' takes (x), not ()"),
        ("goal = item(a)\nitem(x) = x=COLOR -> text(x)", "x is both a parameter and a capture"),
        ("goal = !COLOR*~ ANY", "a yielding repetition (x*~, x+~) stands in an alternative"),
        ("goal = c=COLOR*~ -> nowhere(c)", "unknown action 'nowhere'"),
    ],
)
def test_a_broken_file_is_refused_at_load_saying_where_and_why(text, message):
    # an error of the installation, never mistaken for a refusal of an instruction
    assert not issubclass(GrammarFileError, PlanningError)
    with pytest.raises(GrammarFileError, match=re.escape(message)):
        grammar(text)


def test_the_shipped_grammar_files_load_and_are_read_whole():
    g = english_grammar()
    assert set(FILES) == {p.name for p in ENGLISH.glob("*.grammar")}
    assert {"note_clause", "order_clause", "pattern_clause", "ensure_clause"} <= set(g.rules)


def test_every_rule_of_the_shipped_files_is_used():
    """A rule that no rule refers to and no Python method runs is dead text."""
    g = english_grammar()
    bodies = []
    for name in FILES:
        for line in (ENGLISH / name).read_text().splitlines():
            line = line.split("#", 1)[0]
            head = re.match(r"^[a-z_][a-z0-9_]*(\([a-z_, ]*\))?\s*=", line)
            bodies.append(line[head.end() :] if head else line)
    text = "\n".join(bodies)
    python = "\n".join(p.read_text() for p in ENGLISH.parent.rglob("*.py"))
    run_from_python = set(re.findall(r"\.(?:run|rule)\(\s*\"(\w+)\"", python))
    for rule in set(g.rules) - run_from_python:
        assert re.search(rf"(?<![\w$\"]){rule}(?![\w=])", text), f"rule {rule!r} is never used"


def test_notes_from_the_grammar_file_reach_the_program():
    clauses = parse_clauses_of(
        "Sort all cubes by color, blue first. Stop after the final placement."
    )
    assert [type(c).__name__ for c in clauses][-1] == "NoteClause"
    result = RulesPlanner().plan(
        "Sort all cubes by color. Finish all green placements before any blue placement.", None
    )
    assert not result.refused


def test_a_position_the_plan_language_cannot_say_is_refused_not_dropped():
    """ "consecutively, not at the start" without "in the middle": the old rule consumed
    "not at the start" and dropped it; now nothing accounts for those words."""
    ok = RulesPlanner().plan(
        "Sort all cubes by color. Handle all right zone cubes consecutively in the middle of "
        "the sequence, not at the end.",
        None,
    )
    assert not ok.refused
    dropped = RulesPlanner().plan(
        "Sort all cubes by color. Handle all right zone cubes consecutively, not at the start.",
        None,
    )
    assert dropped.refused
    assert "not at the start" in dropped.plan["warning"]


def test_a_readings_group_records_each_reading_and_takes_the_one_asked_for():
    g = grammar(
        """
        goal = {
            | c=COLOR "cube" -> pair(c, cube)   @"names one cube"
            | c=COLOR        -> pair(c, colour) @"names a colour"
        }
        """
    )
    parser = PhraseParser(tokenize("red cube"))
    (color, what) = g.run("goal", parser)
    assert (color.value, what, parser.i) == ("red", "cube", 2)
    [fork] = parser.forks
    assert fork.chosen == 0
    assert fork.readings == ((0, "'red cube' names one cube"), (1, "'red' names a colour"))
    again = PhraseParser(tokenize("red cube"))
    again.choices = {fork.key: 1}
    assert g.run("goal", again)[1] == "colour" and again.i == 1
    alone = PhraseParser(tokenize("red"))
    assert g.run("goal", alone)[1] == "colour" and alone.forks == []  # one reading: no fork


def test_every_reading_of_a_readings_group_must_say_what_it_means():
    with pytest.raises(GrammarFileError, match="reading 2 of a readings group has no"):
        grammar('goal = { "red" @"the colour" | "red" "cube" }')


@pytest.mark.parametrize(
    ("rule", "words", "kind"),
    [
        ("note_clause", "stop after the final placement", "NoteClause"),
        ("pattern_clause", "alternate destination planes as much as possible", "PatternClause"),
    ],
)
def test_a_note_rule_of_the_shipped_grammar_runs_on_its_own(rule, words, kind):
    # the rules of notes.grammar are run by name, with no Python method in between
    parser = PhraseParser(tokenize(words))
    got = english_grammar().run(rule, parser)
    assert type(got).__name__ == kind
    assert parser.end()
