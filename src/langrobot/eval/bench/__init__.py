"""``langrobot bench``: run a suite over seeds and noise levels, judge every run, report.

The parts, bottom to top (docs/bench.md):

- :mod:`.jobs`: what one run is (a task on one seed at one noise level) and the
  file name its record gets;
- :mod:`.judge`: the checker's verdict turned into one of five outcomes;
- :mod:`.asking`: a task's answers taken, and an unanswered question's choices judged;
- :mod:`.runner`: one process's cell running jobs directly (plan, execute);
- :mod:`.queue`: jobs through a Redis stream and consumer group, the worker loop;
- :mod:`.summary`, :mod:`.report`, :mod:`.plots`: ``summary.json``, ``report.md``
  and the PNG plots, beside the thesis's figures (:mod:`.thesis`);
- :mod:`.coordinator`: the ``langrobot bench`` run from start to end.
"""

from langrobot.eval.bench.jobs import BenchError, BenchJob, PlannerKind, parse_noise, parse_seeds
from langrobot.eval.bench.judge import Outcome, Phase, Verdict, judge

__all__ = [
    "BenchError",
    "BenchJob",
    "Outcome",
    "Phase",
    "PlannerKind",
    "Verdict",
    "judge",
    "parse_noise",
    "parse_seeds",
]
