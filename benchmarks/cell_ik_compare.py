"""Closed-form IK vs mink's differential IK on the cell's arm: time, iterations, convergence.

Run: ``python benchmarks/cell_ik_compare.py`` (needs the ``bench`` extra:
``pip install 'langrobot[bench]'``, which installs mink and its QP solver daqp).

Targets: the tool pointing down at 18 points over the grid (3 x 3 x {pick, travel
height}). mink solves from the home pose with a ``FrameTask`` on the tool site
(daqp, 0.01 s integration steps, up to 500 iterations, converged below 0.01 mm).
"""

from __future__ import annotations

import json
import time

import numpy as np

from langrobot.cell.kinematics import forward, home_q, solve_ik
from langrobot.cell.sim import MujocoCell
from langrobot.world.scene import SceneSpec

BENCH_HINT = "pip install 'langrobot[bench]'"
"""How to install what this benchmark compares against."""


def main() -> None:
    try:
        import daqp  # noqa: F401  (mink's QP solver, chosen by name below)
        import mink
    except ImportError as exc:
        raise SystemExit(
            f"cell_ik_compare needs the bench extra (mink and its QP solver daqp; {exc.name} "
            f"is not installed): {BENCH_HINT}"
        ) from None

    cell = MujocoCell(SceneSpec(seed=0, cubes={}))
    model = cell.model
    cfg = mink.Configuration(model)
    task = mink.FrameTask("tool", "site", position_cost=1.0, orientation_cost=1.0)
    pts = [(x, y, z) for x in (0.85, 1.45, 2.05) for y in (-0.6, 0.0, 0.6) for z in (0.45, 0.86)]
    iters, secs, errs = [], [], []
    for x, y, z in pts:
        q0 = np.zeros(model.nq)
        q0[:6] = home_q()
        cfg.update(q0)
        rot = forward(solve_ik(x, y, z))[1]
        task.set_target(
            mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(rot), np.array([x, y, z]))
        )
        t0 = time.perf_counter()
        err, it = float("inf"), 0
        while it < 500 and err > 1e-5:
            vel = mink.solve_ik(cfg, [task], 0.01, "daqp", damping=1e-6)
            cfg.integrate_inplace(vel, 0.01)
            it += 1
            err = float(np.linalg.norm(task.compute_error(cfg)[:3]))
        secs.append(time.perf_counter() - t0)
        iters.append(it)
        errs.append(err)
    t0 = time.perf_counter()
    for _ in range(100):
        for p in pts:
            solve_ik(*p)
    closed = (time.perf_counter() - t0) / (100 * len(pts))
    print(
        json.dumps(
            {
                "targets": len(pts),
                "mink_not_converged": sum(e > 1e-4 for e in errs),
                "mink_iterations_median": float(np.median(iters)),
                "mink_ms_median": round(1000 * float(np.median(secs)), 2),
                "closed_form_us": round(1e6 * closed, 2),
            }
        )
    )
    cell.close()


if __name__ == "__main__":
    main()
