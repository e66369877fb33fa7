"""The phrase rules of ``english/phrases.grammar`` (places, colour lists, cube phrases,
transfer items and their prepositional phrases), run by name."""

from __future__ import annotations

import pytest

from langrobot.planning.english.frames import Place, PlaceKind
from langrobot.planning.english.grammar import english_grammar
from langrobot.planning.english.phrases import PhraseParser
from langrobot.planning.words.lexicon import tokenize
from langrobot.world.locations import COLOR_PLATES, Color, Plate, Zone


def parser(words: str) -> PhraseParser:
    return PhraseParser(tokenize(words), english_grammar())


def run(rule: str, p: PhraseParser):
    return english_grammar().run(rule, p)


@pytest.mark.parametrize(
    ("role", "words", "place", "left"),
    [
        ("src", "the right zone", Place(PlaceKind.ZONE, zone=Zone.RIGHT), 0),
        ("src", "the left side of the table", Place(PlaceKind.ZONE, zone=Zone.LEFT), 0),
        (
            "src",
            "the top and bottom zones",
            Place(PlaceKind.ZONE, zones=(Zone.TOP, Zone.BOTTOM)),
            0,
        ),
        ("src", "the bottom , then", Place(PlaceKind.ZONE, zone=Zone.BOTTOM), 2),
        ("src", "the storage stack", Place(PlaceKind.PLATE, plate=Plate.STORAGE), 0),
        ("src", "the stack on the storage plate", Place(PlaceKind.PLATE, plate=Plate.STORAGE), 0),
        ("src", "all three stacks", Place(PlaceKind.STACKS, plates=COLOR_PLATES), 0),
        (
            "dst",
            "the red and blue planes",
            Place(PlaceKind.STACKS, plates=(Plate.RED, Plate.BLUE)),
            0,
        ),
        ("dst", "the green cube", Place(PlaceKind.ON_CUBE, color=Color.GREEN, definite=True), 0),
        ("dst", "a green cube", Place(PlaceKind.ON_CUBE, color=Color.GREEN), 0),
        ("dst", "their own color planes", Place(PlaceKind.MATCHING), 0),
        ("dst", "where it was", Place(PlaceKind.ORIGIN), 0),
        ("dst", "that .", Place(PlaceKind.REF), 1),
        ("dst", "top of the red plate", Place(PlaceKind.PLATE, plate=Plate.RED), 0),
        ("src", "the mixed stack on the red plate", Place(PlaceKind.BUILT, plate=Plate.RED), 0),
    ],
)
def test_places(role: str, words: str, place: Place, left: int) -> None:
    p = parser(words)
    assert p.rule(f"place_{role}") == place
    assert len(p.t) - p.i == left


@pytest.mark.parametrize(
    ("role", "words"),
    [
        ("src", "the bottom cube"),  # "bottom" alone is a zone only before a boundary
        ("dst", "the bottom ,"),
        ("src", "the green cube"),  # a cube is a destination only
        ("src", "two stacks"),  # the cell has three colour stacks
        ("dst", "top of the right zone"),
        ("dst", "that cube"),
        ("src", "the stack on the right zone"),  # not "the stacks" with words left over
    ],
)
def test_not_places(role: str, words: str) -> None:
    p = parser(words)
    assert p.rule(f"place_{role}") is None
    assert p.i == 0


def test_colour_lists() -> None:
    p = parser("red , green and blue cubes")
    assert (p.rule("color_list") or ()) == (Color.RED, Color.GREEN, Color.BLUE)
    assert p.t[p.i].text == "cubes"
    p = parser("red then green")
    assert (p.rule("color_list") or ()) == (Color.RED,)
    assert (p.rule("color_list_then") or ()) == ()  # the position stays after "red"
    p = parser("red then green")
    assert (p.rule("color_list_then") or ()) == (Color.RED, Color.GREEN)
    assert (parser("the red").rule("color_list") or ()) == ()


@pytest.mark.parametrize(
    ("words", "text", "kind", "count", "left"),
    [
        ("them both", "them both", "them", 2, 0),
        ("both from storage", "both", "them", 2, 2),
        ("all three of them", "all three of them", "them", 3, 0),
        ("those two red cubes", "those two red cubes", "them", 2, 0),
        ("the same cube", "the same cube", "it", None, 0),
        ("the cubes you moved last time", "the cubes moved last time", "them", None, 0),
        ("blue to the blue plane", "blue", "color", None, 4),
    ],
)
def test_references(words: str, text: str, kind: str, count: int | None, left: int) -> None:
    p = parser(words)
    got = run("cubes", p)
    assert got is not None and got.ref is not None
    assert (got.text, got.ref.kind.value, got.ref.count) == (text, kind, count)
    assert len(p.t) - p.i == left


def test_both_before_a_noun_selects() -> None:
    got = run("cubes", parser("both red cubes"))
    assert got is not None and got.ref is None and got.count == 2


def test_exceptions_and_postmodifiers() -> None:
    assert parser("except the blue ones").rule("exception") == ((Color.BLUE,), None)
    assert parser("except the ones in the right zone").rule("exception") == (
        (),
        Place(PlaceKind.ELSEWHERE, zone=Zone.RIGHT),
    )
    assert parser("except the ones on the surface").rule("exception") is None
    assert run("postmodifier", parser("that was under it")) == Place(PlaceKind.UNDER)
    assert run("postmodifier", parser("on the red plane")) is None  # a destination
    assert run("postmodifier", parser("on the red plane to")) == Place(
        PlaceKind.PLATE, plate=Plate.RED
    )
    assert run("postmodifier", parser("at the top of the red plate first")) is None


@pytest.mark.parametrize(
    ("words", "order", "colors"),
    [
        ("in that order", "in_that_order", ()),
        ("in reverse order", "reverse", ()),
        ("in order blue , then green , then red", "colors", (Color.BLUE, Color.GREEN, Color.RED)),
        ("one by one", "in_that_order", ()),
    ],
)
def test_order_words_set_the_order(words: str, order: str, colors: tuple) -> None:
    from langrobot.planning.english.frames import MoveClause
    from langrobot.planning.english.phrases import apply_order

    clause = MoveClause("move", [])
    got = run("order_words", parser(words))
    assert got is not None
    apply_order(clause, got)
    assert clause.order is not None and clause.order.value == order
    assert tuple(clause.order_colors or ()) == colors
    assert run("order_words", parser("in the order from left")) is None


_CUBES = {None: "the cubes", 1: "the cube", 2: "two cubes"}
"""A cube phrase of so many cubes, for the prepositional phrases after it."""


@pytest.mark.parametrize(
    ("words", "count", "source", "dest", "left"),
    [
        ("from the right zone to the red plane", None, "right zone", "red plane", 0),
        ("back", 1, None, "origin", 0),
        ("back where it came from", 1, None, "origin", 0),
        ("to the red plane back where it came from", 1, None, "red plane", 4),  # restated
        ("on top", 1, None, "last", 0),
        ("down", 1, None, None, 0),
        ("from the right zone from the left zone", 1, "right zone", None, 4),  # a second source
        ("to the red plane to the blue plane", 1, None, "red plane", 4),  # a second destination
        ("to the moon", 1, None, None, 3),  # no place after "to": nothing is added
        ("on top of each other on the blue plate", 2, None, "blue plane", 0),
        ("on top of each other on the blue plate", 1, None, "each", 5),
        ("on top of each other on the table", 2, None, None, 8),  # several cubes: a plate
        ("out of", 1, None, None, 2),
    ],
)
def test_prepositions(words: str, count, source, dest, left) -> None:
    # the phrases stop before the first that contradicts the item (the yielding
    # repetition of transfer_places gives it back), with no action moving the cursor
    p = parser(f"{_CUBES[count]} {words}")
    item = run("transfer(move)", p)
    assert item is not None
    assert (item.source.describe() if item.source else None) == source
    assert (item.dest.describe() if item.dest else None) == dest
    assert len(p.t) - p.i == left


def test_a_rank_and_the_colour_landed_on() -> None:
    p = parser("the cube to the red plane , on top of the green one second")
    item = run("transfer(move)", p)
    assert (item.dest, item.over, item.rank) == (
        Place(PlaceKind.PLATE, plate=Plate.RED),
        Color.GREEN,
        2,
    )
    p = parser("first red cube")
    item = run("places(open)", p)
    assert p.i == 0 and item.rank is None


def test_places_before_the_object_must_say_where() -> None:
    assert run("places(first)", parser("on the red plane the green cube")).dest == Place(
        PlaceKind.PLATE, plate=Plate.RED
    )
    p = parser("first the green cube")
    assert run("places(first)", p) is None and p.i == 0
    sourced = run("places(sourced)", parser("to the red plane"))
    assert sourced.source == Place(PlaceKind.ORIGIN)  # a source is not read again
    p = parser("from the left zone")
    assert run("places(sourced)", p).source == Place(PlaceKind.ORIGIN) and p.i == 0


def test_parentheses() -> None:
    from langrobot.planning.english.phrases import GrammarError

    item = run("transfer(move)", parser("two cubes ( one from center and one from right )"))
    assert item is not None and item.cubes.split == (
        (1, Place(PlaceKind.ZONE, zone=Zone.CENTER)),
        (1, Place(PlaceKind.ZONE, zone=Zone.RIGHT)),
    )
    item = run("transfer(move)", parser("two cubes ( both from center )"))
    assert item.source == Place(PlaceKind.ZONE, zone=Zone.CENTER)
    p = parser("two cubes ( both red )")
    assert run("transfer(move)", p) is not None and p.i == 2
    assert run("transfer(move)", parser("the cube ( one from center from right )")) is None
    with pytest.raises(GrammarError, match="splits"):
        run("transfer(move)", parser("two cubes ( one from center )"))


@pytest.mark.parametrize(
    ("words", "fields", "left"),
    [
        (
            "both center red cubes",
            dict(count=2, exact=True, colors=("red",), source="center zone"),
            0,
        ),
        ("the other blue cube", dict(count=1, remaining=True, colors=("blue",), definite=True), 0),
        ("two of the red cubes", dict(count=2, colors=("red",), definite=True), 0),
        ("the one in the left zone", dict(count=1, anaphoric=True, source="left zone"), 0),
        ("the reds and the greens", dict(count=None, colors=("red", "green")), 0),
        ("one cube of each color", dict(count=1, per_color=True), 0),
        ("the rest of the cubes", dict(remaining=True), 0),
        ("everything except the blue cubes", dict(exclude=("blue",)), 0),
        ("all .", dict(count=None, colors=()), 1),
        ("the red cube in storage to", dict(source="storage area"), 1),
        ("all non-red cubes not yet sorted", dict(exclude=("red",), unsorted=True), 0),
        ("the top two cubes of the storage stack", dict(count=2, top=True, exact=False), 0),
    ],
)
def test_selections(words: str, fields: dict, left: int) -> None:
    p = parser(words)
    got = p.rule("selection")
    assert got is not None
    for name, want in fields.items():
        value = getattr(got, name)
        if name in ("colors", "exclude"):
            value = tuple(c.value for c in value)
        elif name == "source":
            value = value.describe() if value is not None else None
        assert value == want, name
    assert len(p.t) - p.i == left


@pytest.mark.parametrize(
    "words",
    [
        "green blue cube",  # one cube has one colour
        "the non cube",
        "a second cube",  # an ordinal after "the" only
        "the red cubes except the red ones",  # nothing is left
        "the bottom cube of the storage stack in the left zone",  # two places
    ],
)
def test_not_selections(words: str) -> None:
    assert parser(words).rule("selection") is None


def transfer(words: str, verb: str):
    return run(f"transfer({verb})", parser(words))


def test_transfer_items() -> None:
    p = parser("the red cube from the right zone to the blue plane ( both from center )")
    item = run("transfer(move)", p)
    assert item is not None and item.cubes.colors == (Color.RED,)
    assert item.source == Place(PlaceKind.ZONE, zone=Zone.CENTER)  # the parenthesis's
    assert item.dest == Place(PlaceKind.PLATE, plate=Plate.BLUE)
    item = transfer("the storage stack to the red plane", "unstack")
    assert item is not None and item.source == Place(PlaceKind.PLATE, plate=Plate.STORAGE)
    assert not item.cubes.top and item.cubes.count is None  # unstack P: every cube of P
    assert transfer("the storage stack to the red plane", "move") is None
    assert transfer("the right zone to the red plane", "unstack") is None


def test_after_put_where_the_cube_lies_is_where_it_goes_when_nothing_else_says() -> None:
    # the cube phrase reads its place again as prepositions (a second reading, @e in
    # sel_state); after put/place/set the transfer takes that reading where it gives a
    # destination and nothing follows
    bottom = Place(PlaceKind.ZONE, zone=Zone.BOTTOM)
    item = transfer("a red cube in the bottom zone", "put")
    assert (item.dest, item.cubes.source, item.cubes.text) == (bottom, None, "a red cube")
    item = transfer("a red cube in the bottom zone", "move")  # not after move
    assert (item.dest, item.cubes.source) == (None, bottom)
    item = transfer("a red cube in the bottom zone to the blue plane", "put")
    assert (item.dest, item.cubes.source) == (Place(PlaceKind.PLATE, plate=Plate.BLUE), bottom)
    p = parser("a red cube in the bottom zone first")  # the rank follows: where it lies
    item = run("transfer(put)", p)
    assert (item.dest, item.cubes.source, item.rank, p.end()) == (None, bottom, 1, True)


def test_a_place_written_once_applies_to_the_items_before_it() -> None:
    from langrobot.planning.english.frames import Cubes, Ref, RefKind, Transfer

    items = [
        Transfer(Cubes("a")),
        Transfer(Cubes("it", ref=Ref(RefKind.IT))),
        Transfer(
            Cubes("b"), source=Place(PlaceKind.ZONE, zone=Zone.LEFT), dest=Place(PlaceKind.RANDOM)
        ),
    ]
    PhraseParser.distribute(items)
    assert [it.dest for it in items] == [Place(PlaceKind.RANDOM)] * 3
    assert [it.source is not None for it in items] == [True, False, True]
    assert items[0].shared_source and not items[2].shared_source


@pytest.mark.parametrize(
    "text", ["Move two of the rest to the red plane.", "Move both of the others to the blue plane."]
)
def test_a_count_of_the_rest_is_refused_not_dropped(text: str) -> None:
    """The Python rule read "two of the rest" as "the rest" and moved every remaining cube;
    the phrase cannot keep the count, so nothing accounts for it now."""
    from langrobot.planning.rules import RulesPlanner

    assert RulesPlanner().plan(text, None).refused
    assert (
        not RulesPlanner()
        .plan("Sort the red cubes, then move the rest to the storage area.", None)
        .refused
    )
