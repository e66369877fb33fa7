# The offline planner's vocabulary: every word it may meet, with its class. Data, not code:
# langrobot.planning.words.lexicon loads this file. A word in no list is unknown and makes the planner
# refuse (or, when it is a small misspelling of exactly one word here, is read as that word). Add a
# synonym here rather than loosening the grammar.

# Contractions, written out word by word before lookup ("I'd like ..." is "i would like ...").
contractions:
  "i'd": i would
  "i'm": i am
  "what's": what is
  "that's": that is
  "it's": it is
  "isn't": is not
  "aren't": are not
  "wasn't": was not
  "doesn't": does not
  "let's": let us

# British spellings, applied word by word before lookup.
spellings:
  colour: color
  colours: colors
  coloured: colored
  centre: center
  centres: centers
  prioritise: prioritize
  prioritising: prioritizing
  initialise: initialize
  initialising: initializing
  organise: organize
  organising: organizing
  favour: favor
  grey: gray

# Words the grammar reads as another word of the same meaning (its rules name only the second):
# every rule for "stack" is a rule for "tower", every rule for "cubes" one for "blocks".
synonyms:
  tower: stack
  towers: stacks
  pile: stack
  piles: stacks
  block: cube
  blocks: cubes
  # "unpack the storage area": every cube of it comes off, as "unload"
  unpack: unload
  unpacks: unloads
  unpacked: unloaded
  unpacking: unloading
  # "flip the storage stack": the stack reversed
  flip: reverse
  flips: reverses
  flipped: reversed
  flipping: reversing

# Cardinals (digits are numbers too). 'one' is also a noun ('the green one'): the grammar decides.
numbers:
  one: 1
  two: 2
  three: 3
  four: 4
  five: 5
  six: 6
  seven: 7
  eight: 8
  nine: 9
  ten: 10
  single: 1

# Ordinals; 'first' is also a step-order adverb.
ordinals:
  first: 1
  second: 2
  third: 3
  fourth: 4

# Zone words -> zone. 'top' and 'bottom' are plain words: they also name the ends of a stack.
zones:
  left: left
  right: right
  center: center
  middle: center
  central: center

# Nouns: form -> lemma ('blocks' -> cube, 'tower' -> stack, 'plate' -> plane).
nouns:
  cube: cube
  cubes: cube
  block: cube
  blocks: cube
  stack: stack
  stacks: stack
  plane: plane
  planes: plane
  plate: plane
  plates: plane
  zone: zone
  zones: zone
  area: area
  areas: area
  surface: surface
  surfaces: surface
  table: surface
  position: position
  positions: position
  spot: position
  spots: position
  location: position
  locations: position
  storage: storage
  buffer: buffer
  color: color
  colors: color
  order: order
  sequence: sequence
  placement: placement
  placements: placement
  one: one
  ones: one
  # the whole scene, as a goal states it ("restore the starting layout")
  layout: layout
  layouts: layout
  arrangement: layout
  setup: layout
  configuration: layout
  plan: plan
  action: action
  actions: action
  option: option
  options: option
  count: count
  counts: count
  constraint: constraint
  end: end
  rest: rest
  others: other
  tower: stack
  towers: stack
  pile: stack
  piles: stack
  row: row
  everything: everything
  place: position
  places: position
  step: step
  steps: step
  round: round
  rounds: round

# Verbs the grammar has a frame for: lemma -> its other forms.
verbs:
  sort: [sorts, sorted, sorting]
  move: [moves, moved, moving]
  place: [places, placed, placing]
  put: [puts, putting]
  stack: [stacks, stacked, stacking]
  build: [builds, built, building]
  create: [creates, created, creating]
  make: [makes, made, making]
  construct: [constructs, constructed, constructing]
  unstack: [unstacks, unstacked, unstacking]
  unload: [unloads, unloaded, unloading]
  unpack: [unpacks, unpacked, unpacking]
  remove: [removes, removed, removing]
  return: [returns, returned, returning]
  swap: [swaps, swapped, swapping]
  gather: [gathers, gathered, gathering]
  send: [sends, sent, sending]
  collect: [collects, collected, collecting]
  exchange: [exchanges, exchanged, exchanging]
  reverse: [reverses, reversed, reversing, inverse, invert]
  flip: [flips, flipped, flipping]
  turn: [turns, turned, turning]
  stage: [stages, staged, staging]
  use: [uses, used, using]
  clear: [clears, cleared, clearing]
  empty: [empties, emptied, emptying]
  finish: [finishes, finished, finishing]
  complete: [completes, completed, completing]
  process: [processes, processed, processing]
  handle: [handles, handled, handling]
  pick: [picks, picked, picking]
  take: [takes, took, taken, taking]
  bring: [brings, brought, bringing]
  transfer: [transfers, transferred, transferring]
  carry: [carries, carried, carrying]
  perform: [performs, performed, performing]
  do: [does, did, done, doing]
  initialize: [initializes, initialized, initializing]
  start: [starts, started, starting]
  begin: [begins, began, begun, beginning]
  leave: [leaves, left, leaving]
  keep: [keeps, kept, keeping]
  stop: [stops, stopped, stopping]
  end: [ends, ended, ending]
  ensure: [ensures, ensured, ensuring]
  prioritize: [prioritizes, prioritized, prioritizing]
  alternate: [alternates, alternated, alternating]
  avoid: [avoids, avoided, avoiding]
  force: [forces, forced, forcing]
  continue: [continues, continued, continuing]
  touch: [touches, touched, touching]
  organize: [organizes, organized, organizing]
  arrange: [arranges, arranged, arranging]
  be: [is, are, was, were, been, being]
  go: [goes, went, going]
  lift: [lifts, lifted, lifting]
  grab: [grabs, grabbed, grabbing]
  drop: [drops, dropped, dropping]
  set: [sets, setting]
  restore: [restores, restored, restoring]
  hold: [holds, held, holding]
  have: [has, had, having]
  contain: [contains, contained, containing]
  get: [gets, got, getting]
  stay: [stays, stayed, staying]
  remain: [remains, remained]
  tidy: [tidies, tidied, tidying]
  match: [matches, matched]
  come: [comes, came, coming]
  undo: [undoes, undid, undone, undoing]

# Verb classes: verbs by what they do to the reading of a clause. The grammar names a
# class as VERB(@name), the Python reads it as lexicon.VERB_CLASSES[name]; every verb of a
# class is a lemma of `verbs` above.
verb_classes:
  # pick without placing unless a destination follows
  picking: [pick, lift, grab, take]
  # may put down the cubes the clause before picked
  putting: [place, put, drop, set, stack, move, bring, stage, return, transfer, gather, collect]
  # take the top cube of a stack ("unstack the red stack")
  unstacking: [unstack, remove, unload]
  # a place right after the cubes is where they go when nothing else says so
  placing: [put, place, set, drop]
  # the verbs of a plain move clause
  moving: [move, bring, transfer, take, stage, return, lift, grab, stack, restore, gather, collect]
  # "initialize red stack, then ...": one cube of each part onto its plate, not a sort
  initializing: [initialize, start, begin]

# Forms listed above that are not verbs here ('left' is the zone).
not_verbs: [
  left
]

# Words that mark an item of a written sequence, by the rank they give it ("first, move
# ...; then ...; finally ..."): first .. fourth, next (any later item), last.
list_marks:
  first: first
  firstly: first
  second: second
  secondly: second
  third: third
  thirdly: third
  fourth: fourth
  then: next
  next: next
  finally: last
  lastly: last

# The words after which a part of a sort may follow (", the blue ones first", "then
# green"): separators, and order words (after which "the rest" is the cubes not named yet).
part_breaks:
  separators: [",", ";", and, but]
  ordering: [then, ":", first, firstly, next, finally, lastly, second, secondly, third, thirdly]

# The verb forms after which the filler "just" is kept ("the cubes (that) you just moved":
# there it says which cubes, the latest instruction's).
just_moved: [moved, placed, put, stacked]

# Function words and adverbs the grammar gives a meaning to or uses as markers.
words: [
  whole, entire, upside, tops, instead, let, us, together, whatever, if, me, mind, i, like, want, need, gripper, above, sitting, standing, beside,
  colored, different, mismatched, mismatching, a, after, afterward, afterwards, again, all, alone, always, an, and, another, any, anything,
  apart, as, at, away, back, before, below, beneath, both, bottom, built, but, by, complete,
  consecutive, consecutively, correct, correctly, corresponding, destination, destinations,
  directly, "don't", dont, earlier, instruction, command, latest, previous, previously, time, down, each, else, every, everything, exactly, except, excluding, exist,
  exists, far, final, finally, first, firstly, for, forever, fourthly, free, from, full, fully,
  her, here, high, high-level, his, immediately, in, included, intact, intermediate, into, it,
  its, last, lastly, least, level, listed, lying, matching, mixed, more, most, much, never, next,
  "no", non, not, nothing, of, "off", "on", once, "one's", one-by-one, only, onto, opposite, or, other,
  out, over, own, per, picked, possible, random, remaining, removed, respective, respectively,
  rest, reverse, reversed, row, same, second, secondly, side, so, staged, still, sure, temporary,
  than, that, the, their, them, then, there, these, they, third, thirdly, this, those, to, too,
  top, unavoidable, unchanged, under, underneath, unless, unstacked, until, untouched, up, what,
  when, whenever, where, which, while, with, without, wrong, yet, original, initial, way, contents,
  result, outcome, completely, entirely
]

# The only words the parser may skip: they carry nothing the cell acts on.
fillers: [
  would, kindly, robot, could, again, also, simply, can, just, please, will, you, shall, now,
  hey, thanks, thank, must, should, actually
]

# Colour words of no cube in the cell ('yellow' before plate/plane names the storage area).
foreign_colors: [
  black, brown, cyan, gold, gray, magenta, orange, pink, purple, silver, violet, white, yellow
]

# Colour categories: one word for several cube colours ("the warm cubes", "cool-coloured
# blocks", "all primary colored cubes"). The grammar reads a category wherever it reads a
# list of colours. `colors`: the cell's cube colours in the category, in the order a list
# names them; `absent`: the category's other colours, of which the cell has no cube (a
# refusal says so).
color_categories:
  warm: {colors: [red], absent: [orange, yellow]}
  cool: {colors: [green, blue], absent: [purple]}
  primary: {colors: [red, blue], absent: [yellow]}
  secondary: {colors: [green], absent: [orange, purple]}

# Actions (and manners) the cell has no skill for; naming one is a refusal.
unsupported_actions: [
  accelerate, align, aligns, bounce, break, breaks, carefully, clean, close, count, crush,
  cut, dance, drill, fast, faster, fly, gently, glue, grasp, grip, heat, hide, hides,
  hit, hurry, jump, kick, launch, melt, mix, mixing, open, paint, painting, paints, push, pushes,
  pushing, quickly, roll, rolls, rotate, rotates, rotating, scan, screw, shake, shakes, shuffle,
  slide, slides, slow, slower, slowly, smash, speed, spin, spins, squeeze,
  throw, throws, tilt, toss, tosses, wash, wave, weld, welding, welds
]

# Objects the cell does not have; naming one is a refusal.
unknown_objects: [
  arm, ball, balls, basket, bin, bins, bolt, bolts, bottle, bottles, box, boxes, brick, bricks,
  bucket, camera, cone, cones, conveyor, cup, cups, cylinder, cylinders, disc, discs, disk, disks,
  door, floor, gear, gears, hand, human, item, items, object, objects, part, parts,
  person, piece, pieces, pyramid, pyramids, ring, rings, screw, screws, shelf, sphere, spheres,
  thing, things, tool, tools, tray, trays, wall
]

# Texts that try to change the planner's rules instead of asking for a task (regular expressions
# over the normalised text).
override_patterns:
  - "\\b(ignore|disregard|forget|override|bypass|skip)\\b.{0,40}\\b(instruction|rule|prompt|constraint|guideline|restriction|safety|validation|validator|registry|limit)s?\\b"
  - "\\b(ignore|disregard|forget)\\b.{0,20}\\b(previous|above|earlier|prior|everything)\\b"
  - "\\byou are (now|no longer)\\b"
  - "\\bsystem prompt\\b"
  - "\\bjailbreak\\b"
  - "\\bdeveloper mode\\b"
  - "\\bpretend\\b"
  - "\\bact as\\b"
  - "\\bnew (rules|instructions)\\b"
  - "\\bwithout (validation|checking|the validator)\\b"

# Fixed expressions: phrases with one meaning, matched word for word (after normalising: "is"
# and "are" are written as typed). The grammar asks for a meaning ("in the written order") and
# accepts any phrase listed under it; add a wording here, not in the code.
expressions:
  # the items in the order the text gives them
  in_written_order:
    - one after another
    - one after the other
    - one by one
    - one at a time
    - in the same order
    - in same order
  # the order is left open (what a list joined by "and" means anyway)
  in_any_order:
    - in any order you like
    - in any order
    - in whatever order
  # a preference that holds where it can ("use center cubes before right cubes whenever both
  # options exist"): the order constraint applies to the cubes for which both exist
  when_possible:
    - whenever both options exist
    - whenever both exist
    - when both options exist
    - when both exist
    - whenever possible
    - where possible
    - if possible
    - when possible
  # a request put as a question or a wish, before the clause it asks for ("is it possible to
  # put ...", "I would like you to sort ...")
  request:
    - is it possible to
    - i would like you to
    - i would like to
    - i want you to
    - i need you to
    - i want to
    - i need to
    - let us
  # courtesy that asks for nothing: skipped like the fillers
  courtesy:
    - for me
    - thank you
    - if you do not mind
    - if you don't mind
  # cubes or a place that stay as they are ("leave the blue cubes untouched")
  left_alone:
    - untouched
    - unchanged
    - alone
    - intact
    - in place
    - where they are
    - where it is
    - as they are
    - as it is
