import sys, json, time
from langrobot.eval.suite import load_suite
from langrobot.planning.parser import read_tokens, program_of, understand
from langrobot.planning.english.reader import readings, NotInGrammar
from langrobot.errors import PlanningError
from langrobot.world.state import WorldState
from langrobot.world.scene import DEFAULT_SCENE

def new(text, state):
    try:
        tokens, _ = read_tokens(text)
        progs = []
        for r in readings(tokens):
            try:
                progs.append(json.dumps(program_of(r, state, text).to_dict()))
            except PlanningError as e:
                progs.append("REFUSED: " + str(e))
        ok = [p for p in progs if not p.startswith("REFUSED")]
        if not ok: return progs[0], len(progs)
        if len(set(ok)) > 1: return "AMBIG", len(progs)
        return ok[0], len(progs)
    except PlanningError as e:
        return "REFUSED: " + str(e), 0

agree = dis = 0
verbose = "-v" in sys.argv
for name in [a for a in sys.argv[1:] if not a.startswith("-")]:
    for t in load_suite(name).tasks:
        state = WorldState.from_scene(t.scene or DEFAULT_SCENE)
        u = understand(t.text, state)
        old = json.dumps(u.program.to_dict()) if u.program else "REFUSED: " + str(u.refusal)
        t0 = time.perf_counter()
        nw, n = new(t.text, state)
        dt = (time.perf_counter() - t0) * 1000
        same = (old == nw) or (old.startswith("REFUSED") and nw.startswith("REFUSED"))
        if same: agree += 1
        else:
            dis += 1
            if verbose:
                print(f"{t.id} [{n} readings {dt:.0f}ms] {t.text}\n   old: {old[:300]}\n   new: {nw[:300]}")
print("agree", agree, "differ", dis)
