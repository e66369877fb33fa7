"""The grammar files' parse kept between processes (issue 24): a second load reads the
trees from the cache folder, a changed file is parsed again, an unreadable entry is
ignored and written again, and the folder follows the environment."""

from __future__ import annotations

from pathlib import Path

import pytest

from langrobot.planning.english.grammar import ENGLISH, FILES, english_grammar
from langrobot.planning.english.phrases import PhraseParser
from langrobot.planning.peg.engine import GrammarFileError, Match, load_grammar
from langrobot.planning.peg.syntax_cache import CACHE_ENV, SUFFIX, SyntaxCache, default_folder
from langrobot.planning.words.lexicon import tokenize

RULES = """
goal =
    | "move" c=COLOR    -> paint(c)
"""


def _paint(m: Match, color: object) -> str:
    return f"painted {color.value}"


ACTIONS = {"paint": _paint}


def load(folder: Path, cache: SyntaxCache):
    return load_grammar(folder, ["test.grammar"], ACTIONS, {}, cache=cache)


def run(g, words: str) -> object:
    return g.run("goal", PhraseParser(tokenize(words), english_grammar()))


@pytest.fixture
def files(tmp_path) -> Path:
    folder = tmp_path / "grammar"
    folder.mkdir()
    (folder / "test.grammar").write_text(RULES)
    return folder


def test_the_second_load_reads_the_trees_from_the_cache(files, tmp_path):
    cache = SyntaxCache(tmp_path / "cache", b"code")
    first = load(files, cache)
    assert (cache.hits, cache.misses) == (0, 1)
    assert len(list((tmp_path / "cache").glob(f"*{SUFFIX}"))) == 1
    second = load(files, SyntaxCache(tmp_path / "cache", b"code"))
    assert run(first, "move red") == run(second, "move red") == "painted red"


def test_a_hit_is_counted_and_the_english_grammar_loads_from_it(tmp_path):
    cache = SyntaxCache(tmp_path / "cache", b"code")
    load_grammar(
        ENGLISH, FILES, english_grammar()._actions, english_grammar()._phrases, cache=cache
    )
    again = SyntaxCache(tmp_path / "cache", b"code")
    g = load_grammar(
        ENGLISH, FILES, english_grammar()._actions, english_grammar()._phrases, cache=again
    )
    assert (again.hits, again.misses) == (1, 0)
    assert g.rules == english_grammar().rules


def test_a_changed_file_or_changed_code_is_parsed_again(files, tmp_path):
    load(files, SyntaxCache(tmp_path / "cache", b"code"))
    (files / "test.grammar").write_text(RULES.replace('"move"', '"shift"'))
    cache = SyntaxCache(tmp_path / "cache", b"code")
    g = load(files, cache)
    assert (cache.hits, cache.misses) == (0, 1)
    assert run(g, "shift red") == "painted red" and run(g, "move red") is None
    newer_code = SyntaxCache(tmp_path / "cache", b"other code")
    load(files, newer_code)
    assert (newer_code.hits, newer_code.misses) == (0, 1)


@pytest.mark.parametrize("garbage", [b"", b"not a pickle", b"\x80\x05K\x01."])
def test_an_unreadable_entry_is_ignored_and_written_again(files, tmp_path, garbage):
    load(files, SyntaxCache(tmp_path / "cache", b"code"))
    (entry,) = (tmp_path / "cache").glob(f"*{SUFFIX}")
    entry.write_bytes(garbage)  # cut short, or something else entirely (here: the int 1)
    cache = SyntaxCache(tmp_path / "cache", b"code")
    g = load(files, cache)
    assert (cache.hits, cache.misses) == (0, 1) and run(g, "move red") == "painted red"
    healed = SyntaxCache(tmp_path / "cache", b"code")
    load(files, healed)
    assert healed.hits == 1


def test_the_checks_still_run_on_a_hit(files, tmp_path):
    load(files, SyntaxCache(tmp_path / "cache", b"code"))
    with pytest.raises(GrammarFileError, match="paint"):
        load_grammar(
            files, ["test.grammar"], {}, {}, cache=SyntaxCache(tmp_path / "cache", b"code")
        )


def test_an_unwritable_folder_only_costs_the_parse(files, tmp_path):
    blocker = tmp_path / "a file"
    blocker.write_text("")
    cache = SyntaxCache(blocker / "cache", b"code")
    assert run(load(files, cache), "move red") == "painted red"


def test_the_folder_follows_the_environment(tmp_path):
    home = Path.home()
    assert default_folder({}) == home / ".cache" / "langrobot" / "grammar"
    assert default_folder({"XDG_CACHE_HOME": str(tmp_path)}) == tmp_path / "langrobot" / "grammar"
    assert (
        default_folder({"XDG_CACHE_HOME": "relative"}) == home / ".cache" / "langrobot" / "grammar"
    )
    assert (
        default_folder({CACHE_ENV: str(tmp_path / "g"), "XDG_CACHE_HOME": "/x"}) == tmp_path / "g"
    )
    assert default_folder({CACHE_ENV: "off"}) is None
    assert SyntaxCache.from_env(b"", {CACHE_ENV: "off"}) is None
