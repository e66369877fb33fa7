"""``langrobot shell``: one cell, one instruction after another, with readline editing and history.

Each line is an instruction: it is planned (on the cell's scene map and its move
history, which the planner sees, so a later instruction can build on an earlier
one), checked, and executed. Lines starting with ``/`` are commands (``/help``).

The cell: without a running ``langrobot executor`` for the prefix, the shell owns
one (a MuJoCo cell in this process, through the same Redis streams as every other
part, so ``langrobot serve`` can watch it). With one running (``--redis-url`` to
another host, or the embedded server beside ``langrobot executor``), the shell
queues its plans for that executor and follows their events; ``/reset`` then
belongs to that executor's owner.
"""

from __future__ import annotations

import argparse
import cmd
import contextlib
import json
import os
import re
import signal
import sys
import threading
from pathlib import Path
from typing import Any

from langrobot.bus import client
from langrobot.bus import messages as m
from langrobot.bus.connection import Connection, add_arguments, from_args
from langrobot.cli.common import (
    ExitCode,
    add_parser,
    add_scene_arguments,
    add_speed_argument,
    format_progress,
    scene_from_args,
)
from langrobot.cli.planner_args import add_planner_arguments, describe_planner, planner_from_args
from langrobot.errors import BusError, LangrobotError, SceneError
from langrobot.plans.limits import InputLimitError, check_instruction
from langrobot.runtime import (
    JSON,
    ExecutionHooks,
    InstructionPlanner,
    PlanResult,
    Question,
    parse_speed,
)
from langrobot.world.scene import SceneSpec, check_seed, load_scene

PROMPT = "langrobot> "
HISTORY_LINES = 1000
COMMAND_ORDER = (
    "run",
    "plan",
    "execute",
    "scene",
    "history",
    "reset",
    "speed",
    "stop",
    "help",
    "quit",
)
"""The order /help lists the commands in (any other command follows, by name)."""
HELP_WORDS = frozenset({"help", "?"})
"""A line starting with one of these asks for help, never the planner."""


def register(sub: argparse._SubParsersAction) -> None:
    p = add_parser(
        sub, "shell", help="an interactive session: one cell, one instruction after another"
    )
    add_scene_arguments(p)
    add_speed_argument(p)
    add_planner_arguments(p)
    p.add_argument(
        "--history-file",
        metavar="FILE",
        help="readline history (default ~/.local/share/langrobot/shell_history)",
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=1800.0,
        metavar="S",
        help="give up on a run after S seconds",
    )
    add_arguments(p)
    p.set_defaults(handler=run)


def history_path(arg: str | None) -> Path:
    if arg:
        return Path(arg)
    base = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(base) / "langrobot" / "shell_history"


def reset_seed(word: str) -> int:
    """The N of ``/reset seed N``: digits only (a seed is a non-negative integer)."""
    if not re.fullmatch(r"[0-9]{1,18}", word):
        raise SceneError(
            f"a seed must be a non-negative integer, got {word[:40]!r} (e.g. /reset seed 3)"
        )
    return check_seed(int(word))


def command_lines(session: cmd.Cmd) -> list[tuple[str, str]]:
    """``(usage, one-line description)`` of every ``/`` command, from its docstring
    (``"/name ARGS: what it does."``); an alias (the same function) is listed once."""
    seen: set[Any] = set()
    lines = []
    names = [name for name in dir(session) if name.startswith("do_")]
    order = {name: i for i, name in enumerate(COMMAND_ORDER)}
    for attr in sorted(names, key=lambda name: (order.get(name[3:], len(order)), name)):
        func = getattr(type(session), attr)
        if func in seen:
            continue
        seen.add(func)
        doc = " ".join((func.__doc__ or "").split())
        usage, _, text = doc.partition(": ")
        first = text.split("; ")[0].split(" (")[0].rstrip(".")
        lines.append((usage or "/" + attr[3:], first))
    return lines


def scene_lines(state: Any) -> list[str]:
    """Each location with its cubes (id and table position in metres), one cube a line."""
    lines = []
    for loc, _colors in state.final().items():
        piles = [p for p in state.piles if p.location.value == loc and p.cubes]
        if not piles:
            lines.append(f"  {loc:13s} -")
            continue
        label = loc
        for pile in piles:
            x, y = pile.xy
            for level, cube in enumerate(pile.cubes):
                on = f", level {level}" if level else ""
                lines.append(f"  {label:13s} {cube:8s} at x {x:.3f}, y {y:+.3f}{on}")
                label = ""
    return lines


class Session(cmd.Cmd):
    """The shell's commands; a line without ``/`` is an instruction."""

    prompt = PROMPT
    intro = (
        "langrobot shell: type an instruction, or /help for the commands. "
        "Ctrl-C stops a running plan, Ctrl-D leaves."
    )

    def __init__(
        self,
        conn: Connection,
        planner: InstructionPlanner,
        *,
        scene: SceneSpec,
        executor: Any | None,
        timeout: float,
    ) -> None:
        super().__init__()
        self.conn = conn
        self.planner = planner
        self.scene = scene
        self.executor = executor
        """The shell's own executor (a SimExecutor), or None when a service owns the cell."""
        self.bus = None
        self.timeout = timeout
        self.last: tuple[str, PlanResult] | None = None
        self.pending: tuple[str, Question] | None = None
        """The last instruction's question, answered by typing a choice's number."""
        self._stop_requested = threading.Event()

    # --- dispatch -----------------------------------------------------------------------

    def onecmd(self, line: str) -> bool:
        line = line.strip()
        if not line:
            return False
        if line == "EOF":
            print()
            return True
        if line.startswith("/"):
            return super().onecmd(line[1:])
        word, _, rest = line.partition(" ")
        if word.lower() in HELP_WORDS:  # "help", "help plan": never an instruction
            self.do_help(rest.strip().lstrip("/"))
            return False
        if self.pending is not None and line.isdigit():
            self._answer(int(line))
            return False
        self.do_run(line)
        return False

    def emptyline(self) -> bool:
        return False

    def completenames(self, text: str, *ignored: Any) -> list[str]:
        """Tab completes the ``/`` commands (an instruction has no completion)."""
        if not text.startswith("/"):
            return []
        return ["/" + name for name in super().completenames(text[1:], *ignored)]

    def default(self, line: str) -> bool:
        print(f"unknown command /{line.split()[0]}; /help lists the commands")
        return False

    # --- commands -----------------------------------------------------------------------

    def do_help(self, arg: str) -> None:
        """/help [COMMAND]: the commands, one line each, or one command in full."""
        name = arg.strip().lstrip("/").lower()
        if name:
            func = getattr(self, f"do_{name}", None)
            if func is None:
                print(f"no command /{name}; /help lists the commands")
                return
            print(" ".join((func.__doc__ or "").split()))
            return
        print("  INSTRUCTION              plan, check and execute an instruction in plain language")
        for usage, text in command_lines(self):
            print(f"  {usage:24s} {text}")
        print("  Ctrl-C stops a running plan; Ctrl-D or /quit leaves.")

    def do_run(self, arg: str) -> None:
        """/run INSTRUCTION: plan, check and execute (the same as typing the instruction)."""
        planned = self._plan(arg)
        if planned is None:
            return
        instruction, result = planned
        self._show_brief(result)
        if self._executable(result):
            self._execute(instruction, result)

    def do_plan(self, arg: str) -> None:
        """/plan INSTRUCTION: plan and check without moving anything; /execute runs it."""
        planned = self._plan(arg)
        if planned is None:
            return
        _, result = planned
        self._show_full(result)
        if self._executable(result):
            print("/execute runs this plan")

    def do_execute(self, arg: str) -> None:
        """/execute: run the last plan again (made with /plan or by an instruction); the
        executor checks it on the cell as it is now."""
        if self.last is None:
            print("no plan yet: /plan INSTRUCTION or an instruction first")
            return
        instruction, result = self.last
        if self._executable(result):
            self._execute(instruction, result)

    def do_scene(self, arg: str) -> None:
        """/scene: every location and the cubes on it, with their positions (the executor's
        scene map)."""
        state = self._state()
        print(f"  seed {state.seed}")
        for line in scene_lines(state):
            print(line)
        if state.held:
            print(f"  on the suction cup: {state.held}")

    def do_history(self, arg: str) -> None:
        """/history: the cell's move history, as the planner sees it."""
        moves = client.history(self.conn)
        if not moves:
            print("no moves yet")
        for i, mv in enumerate(moves, start=1):
            print(f"  {i}. {mv.get('cube')} ({mv.get('color')}) {mv.get('from')} -> {mv.get('to')}")

    def do_reset(self, arg: str) -> None:
        """/reset [seed N | FILE]: start the cell over (the scene, another seed or a scene file);
        the move history starts over too."""
        if self.executor is None:
            print("the cell belongs to a `langrobot executor` service; reset it there")
            return
        words = arg.split()
        try:
            if not words:
                scene = self.scene
            elif words[0] == "seed" and len(words) == 2:
                scene = self.scene.with_seed(reset_seed(words[1]))
            elif len(words) == 1:
                scene = load_scene(words[0])
            else:
                raise ValueError("use /reset, /reset seed N or /reset FILE")
        except (ValueError, LangrobotError, OSError) as exc:
            print(f"cannot reset: {exc}")
            return
        self.executor.reset(scene)
        self.scene = scene
        self.conn.client.set(self.conn.keys.scene, m.dumps(self.executor.scene_map()))
        if self.bus is not None:  # a reset cell begins a new history
            self.bus.executor.new_cell_session()
        print(f"reset to seed {scene.seed}")
        self.do_scene("")

    def do_stop(self, arg: str) -> None:
        """/stop: halt the plan the cell is running (Ctrl-C does it for the shell's own run)."""
        job = client.request_stop(self.conn)
        print(f"stop requested for job {job}" if job else "nothing is running")

    def do_speed(self, arg: str) -> None:
        """/speed [X]: how fast the cell's runs go, X being 1 for real time, 2, 10 or max;
        without X, the pace now."""
        if arg.strip():
            try:
                client.set_pace(self.conn, parse_speed(arg))
            except ValueError as exc:
                print(f"cannot set the speed: {exc}")
                return
        print(f"speed: {client.pace(self.conn).describe()}")

    def do_quit(self, arg: str) -> bool:
        """/quit: leave the shell (so does Ctrl-D)."""
        return True

    do_exit = do_quit

    # --- helpers ------------------------------------------------------------------------

    def _state(self):
        from langrobot.world.scene_map import state_from_scene_map
        from langrobot.world.state import WorldState

        sm = client.scene_map(self.conn)
        return state_from_scene_map(sm) if sm else WorldState.from_scene(self.scene)

    def _plan(self, text: str) -> tuple[str, PlanResult] | None:
        try:
            instruction = check_instruction(text).strip()
        except InputLimitError as exc:
            print(f"error: {exc}")
            return None
        from langrobot.web.previews import plan_safely

        result = plan_safely(
            self.planner, instruction, client.scene_map(self.conn), client.history(self.conn)
        )
        self.last = (instruction, result)
        question = result.question
        self.pending = (instruction, question) if question is not None else None
        return instruction, result

    def _answer(self, n: int) -> None:
        """Choice ``n`` of the pending question: re-planned and validated, then run."""
        from langrobot.cli.answering import answered_lines
        from langrobot.planning.choosing import plan_choice

        assert self.pending is not None
        instruction, question = self.pending
        self.pending = None
        if n == 0:  # none of these
            print("none of these: the refusal stands; nothing moved")
            return
        result = plan_choice(
            self.planner,
            self.scene,
            question,
            n,
            client.scene_map(self.conn),
            client.history(self.conn),
        )
        if 1 <= n <= len(question.choices):
            instruction = question.choices[n - 1].instruction or instruction
        else:
            self.pending = (instruction, question)
        self.last = (instruction, result)
        for line in answered_lines(result.planning):
            print(line)
        self._show_brief(result)
        if self._executable(result):
            self._execute(instruction, result)

    @staticmethod
    def _executable(result: PlanResult) -> bool:
        if result.refused:
            from langrobot.cli.answering import question_lines

            print(f"refused: {result.plan['warning']}")
            print("nothing moved")
            for line in question_lines(result.planning, "(type a number to choose)", option=None):
                print(line)
            return False
        if not (result.validation or {}).get("ok"):
            errors = (result.validation or {}).get("errors") or []
            print("invalid plan: " + "; ".join(e.get("message", "") for e in errors))
            print("nothing moved")
            return False
        return True

    @staticmethod
    def _show_brief(result: PlanResult) -> None:
        steps = (result.plan or {}).get("children") or []
        if steps:
            names = ", ".join(s.get("behaviour", "?") for s in steps)
            print(f"plan: {len(steps)} steps ({names})")

    @staticmethod
    def _show_full(result: PlanResult) -> None:
        if result.program is not None:
            print("task program:")
            print(json.dumps(result.program, indent=2))
        for i, step in enumerate((result.plan or {}).get("children") or [], start=1):
            params = ", ".join(f"{k}={v!r}" for k, v in step.items() if k != "behaviour")
            print(f"  {i:3d}. {step.get('behaviour')}({params})")
        validation = result.validation or {}
        if validation.get("ok"):
            print("validation: ok")
            print("predicted final state:")
            for loc, colors in validation.get("predicted_final", {}).items():
                print(f"  {loc:13s} {', '.join(colors) if colors else '-'}")

    def _execute(self, instruction: str, result: PlanResult) -> None:
        job = client.submit_planned(self.conn, instruction, result, client="shell")
        total = len(result.plan.get("children") or [])
        self._stop_requested.clear()
        with self._ctrl_c_stops(job):
            try:
                if self.bus is not None:  # the shell's own cell runs in this thread
                    record = self.bus.wait(job, timeout=self.timeout)
                else:
                    for event in client.follow(self.conn, job, timeout=self.timeout):
                        self._progress(event, total)
                    record = client.wait_record(self.conn, job, timeout=30)
            except BusError as exc:
                print(f"error: {exc}")
                return
        ex = record.get("execution") or {}
        print(f"{record.get('status')}: {record.get('message')}")
        if ex.get("failure_reason") and ex.get("failure_reason") != "stopped":
            print(f"  failure: {ex['failure_reason']} in {ex.get('failed_behaviour')}")
        for mv in record.get("moves") or []:
            print(f"  moved {mv['cube']} ({mv['color']}): {mv['from']} -> {mv['to']}")

    def progress_hooks(self) -> ExecutionHooks:
        """Hooks that print each step of the shell's own cell as it runs."""
        return ExecutionHooks(on_event=lambda e: self._progress(e, None))

    def loop(self) -> None:
        """:meth:`cmdloop`; Ctrl-C at the prompt clears the line instead of leaving."""
        intro = self.intro
        while True:
            try:
                self.cmdloop(intro)
                return
            except KeyboardInterrupt:
                print("^C")
                intro = ""

    @staticmethod
    def _progress(event: JSON, total: int | None) -> None:
        line = format_progress(event, total)
        if line:
            print(line, flush=True)

    @contextlib.contextmanager
    def _ctrl_c_stops(self, job: str):
        """During a run, Ctrl-C asks the executor to halt it at its next tick."""
        if threading.current_thread() is not threading.main_thread():
            yield
            return

        def handler(_signum: int, _frame: Any) -> None:
            print("\nstopping ...", flush=True)
            threading.Thread(target=client.request_stop, args=(self.conn, job), daemon=True).start()

        previous = signal.signal(signal.SIGINT, handler)
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)


def _exit(_signum: int, _frame: Any) -> None:
    raise SystemExit(0)


def _readline(path: Path):
    try:
        import readline
    except ImportError:  # pragma: no cover - Windows without pyreadline
        return None
    with contextlib.suppress(OSError):
        readline.read_history_file(path)
    readline.set_history_length(HISTORY_LINES)
    readline.set_completer_delims(readline.get_completer_delims().replace("/", ""))
    return readline


def run(args: argparse.Namespace) -> int:
    scene = scene_from_args(args)
    planner = planner_from_args(args, scene)
    try:
        conn = from_args(args, role="shell")
    except BusError as exc:
        print(f"langrobot shell: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    from langrobot.bus.inprocess import InProcessBus
    from langrobot.web.server import InProcessPlanner, executor_running

    hist = history_path(args.history_file)
    hist.parent.mkdir(parents=True, exist_ok=True)
    rl = _readline(hist)
    own_planner = None
    executor = None
    session: Session | None = None
    try:
        running = executor_running(conn)
        if running is None:
            from langrobot.pipeline import default_executor

            executor = default_executor(scene)
            session = Session(conn, planner, scene=scene, executor=executor, timeout=args.timeout)
            session.bus = InProcessBus(
                conn,
                planner,
                executor,
                hooks=session.progress_hooks(),
                block_ms=100,
                pace=args.speed,
            )
            where = "this shell's own cell"
        else:
            if not client.status(conn)["planners"]:
                own_planner = InProcessPlanner(conn, lambda: planner, name="shell-planner")
                own_planner.start()
            session = Session(conn, planner, scene=scene, executor=None, timeout=args.timeout)
            if args.speed is not None:  # the other executor's cell goes at this pace from now on
                client.set_pace(conn, args.speed)
            where = f"the cell of executor {running.get('name')} (pid {running.get('pid')})"
        print(f"redis: {conn.display_url} (prefix {conn.prefix!r}); {where}")
        print(f"planner: {describe_planner(planner)}")
        signal.signal(signal.SIGTERM, _exit)  # end like /quit: history saved, the cell closed
        # Ctrl-C clears the line even when the shell was started with SIGINT ignored (as a
        # non-interactive shell starts background jobs): Python keeps an inherited SIG_IGN
        signal.signal(signal.SIGINT, signal.default_int_handler)
        session.loop()
    except KeyboardInterrupt:
        print()
    except BusError as exc:
        print(f"langrobot shell: error: {exc}", file=sys.stderr)
        return ExitCode.UNAVAILABLE
    finally:
        if rl is not None:
            with contextlib.suppress(OSError):
                rl.write_history_file(hist)
        if session is not None and session.bus is not None:
            session.bus.close()
        if own_planner is not None:
            own_planner.stop()
        if executor is not None:
            executor.cell.close()
        conn.close()
    return ExitCode.OK
