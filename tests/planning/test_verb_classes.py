"""Verb classes and list marks live once, in ``english/lexicon.yaml`` (issue 18): the
grammar names a class as ``VERB(@name)``, the Python reads the same lists."""

from __future__ import annotations

import textwrap

import pytest

from langrobot.planning.english.grammar import english_grammar
from langrobot.planning.english.phrases import PICK_VERBS, PUT_VERBS, UNSTACK_VERBS, PhraseParser
from langrobot.planning.peg.engine import GrammarFile, GrammarFileError
from langrobot.planning.words.lexicon import LIST_MARKS, VERB_CLASSES, VERBS, tokenize


def grammar(text: str) -> GrammarFile:
    return GrammarFile([("test.grammar", textwrap.dedent(text))], {}, {})


def test_every_verb_of_a_class_is_a_verb_lemma_of_the_lexicon():
    assert set(VERB_CLASSES) == {
        "picking",
        "putting",
        "unstacking",
        "placing",
        "moving",
        "initializing",
    }
    for name, verbs in VERB_CLASSES.items():
        assert verbs, name
        assert all(VERBS.get(v) == v for v in verbs), name


def test_the_python_reads_the_classes_of_the_lexicon():
    assert VERB_CLASSES["picking"] == PICK_VERBS
    assert VERB_CLASSES["putting"] == PUT_VERBS
    assert VERB_CLASSES["unstacking"] == UNSTACK_VERBS
    assert LIST_MARKS["firstly"] == "first" and LIST_MARKS["finally"] == "last"


def test_the_small_word_lists_come_from_the_lexicon():
    from langrobot.planning.english import sort_actions
    from langrobot.planning.words.lexicon import JUST_MOVED, ORDERING_WORDS, PART_SEPARATORS

    assert sort_actions._BREAKS == PART_SEPARATORS | ORDERING_WORDS
    assert "then" in ORDERING_WORDS and "," in PART_SEPARATORS and "," not in ORDERING_WORDS
    assert sorted(JUST_MOVED) == ["moved", "placed", "put", "stacked"]
    assert VERB_CLASSES["initializing"] == {"initialize", "start", "begin"}


@pytest.mark.parametrize(
    ("words", "lemma"),
    [("set the cube", "set"), ("placing it", "place"), ("move it", None), ("unstack it", None)],
)
def test_a_verb_class_in_a_grammar_matches_the_verbs_of_that_class(words, lemma):
    g = grammar("goal = ^VERB(@placing) ANY")
    assert g.run("goal", PhraseParser(tokenize(words))) == lemma


def test_an_unknown_verb_class_is_refused_at_load_naming_the_classes():
    with pytest.raises(GrammarFileError, match=r"unknown verb class @nowhere; .* @placing"):
        grammar("goal = VERB(@nowhere)")


def test_the_shipped_grammar_names_the_move_verbs_by_class():
    g = english_grammar()
    for words, verb in [("unload the storage stack", "unload"), ("drop it", "drop")]:
        assert (
            g.run(
                "unstacking_verb" if verb == "unload" else "placing_verb",
                PhraseParser(tokenize(words), g),
            )
            == verb
        )
