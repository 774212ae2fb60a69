"""Time to error on the k = 3 cantilever: every element of ours against Exudyn's cable.

The model, the rows and the summary are :mod:`ancf_fem.studies.scenes.cantilever`
(the beam of ``demos/cantilever.py``, L/h = 100, under the dead tip force
k = P L^2 / EI = 3, against the extensible elastica with the same EA and EI)
for every element that can model it, and, with the optional extra ``peers``
(``pip install -e .[peers]``), Exudyn's planar ANCF cable ``ObjectANCFCable2D``
in the same process (:mod:`ancf_fem.studies.scenes.exudyn_peer`) in its two
integration variants. Each repeat builds a fresh model and solves it, medians
of 3 (1 with ``--quick``), after one unprinted warm-up solve per code. Run as
a script it pins BLAS to one thread (``blas_threads``; see the comment at the
imports), as Exudyn runs on one.

Prints one JSON object per (code, element, variant, mesh) with ``code``,
``element``, ``variant``, ``n_elements``, ``n_dofs`` (all coordinates, the
clamped ones included), ``error``, ``tip``, ``newton_iterations``,
``t_solve_s``, ``t_build_s``, ``converged``, ``converges_to`` (and
``settings``, ``version``, ``assembler``, ``loop``, ``blas_threads``; our planar cable
once more with ``solve_static(loop="compiled")``, variant ``"loop=compiled"``); then a line per code checking
its planar cable on docs/benchmarks.rst sec. 1 (L = 2, b = h = 0.1, E = 2.07e11,
k = 3: the 12-digit tip of the extensible rod, at 128 and 256 elements); then one
summary line (``time_to_error``) with, for each (code, element,
variant), the time to reach 1e-3 L and 1e-6 L and the ratios of our planar
cable to Exudyn's; with ``--profile`` a last line with the cProfile of our
planar cable at the first mesh that reaches 1e-6 L (:func:`profile_solve`).
Without Exudyn a line ``{"peer": "exudyn", "skipped": true, ...}`` says so.

    python benchmarks/bench_cantilever.py [--quick] [--label NAME] [--profile]
"""

import os
import sys

# One BLAS thread (Exudyn runs with numberOfThreads = 1), set before numpy loads OpenBLAS: on this
# 2-core machine its default 2 threads make the small dense eigh of solve_static's stability check
# 3-8x slower whenever another process is busy (16 elements: 6 ms -> 25 ms). An environment
# variable set by the caller wins; the rows record it ("default" if unset and numpy was loaded
# before this module).
if "numpy" not in sys.modules:
    for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_name, "1")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import json  # noqa: E402
import pstats  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from skfem import MeshLine1  # noqa: E402

from ancf_fem import Material, RectangularSection  # noqa: E402
from ancf_fem.elements import cable_coordinates  # noqa: E402
from ancf_fem.model.bodies.cable import Cable  # noqa: E402
from ancf_fem.model.system.supports import free_coordinates  # noqa: E402
from ancf_fem.solvers.static import solve_static  # noqa: E402
from ancf_fem.studies.scenes.cantilever import (ELEMENTS, MESHES, QUICK_MESHES, build,  # noqa: E402
                                                run_exudyn, run_ours, target_key, time_to_error)
from ancf_fem.studies.scenes.exudyn_peer import (PEER_ELEMENT, PEER_VARIANTS,  # noqa: E402
                                                 build_cantilever, load_exudyn, peer_skipped_row,
                                                 static_solve)

#: docs/benchmarks.rst sec. 1, extensible variant: L = 2, b = h = 0.1, E = 2.07e11, k = 3
SEC1 = dict(length=2.0, E=2.07e11, side=0.1, tip_displacement=(-0.508537304326, -1.207239854549))


def _sec1_line(code, element, meshes):
    """The check line: ``meshes`` are (n_elements, converged, iterations, tip displacement)."""
    reference = np.array(SEC1["tip_displacement"])
    return {"check": "docs/benchmarks.rst sec. 1 extensible (L=2, b=h=0.1, E=2.07e11, k=3)",
            "code": code, "element": element, "variant": "default",
            "reference_tip_displacement": list(SEC1["tip_displacement"]),
            "meshes": [{"n_elements": n, "converged": converged, "newton_iterations": iterations,
                        "tip_displacement": [float(x) for x in u],
                        "deviation_m": float(np.max(np.abs(np.asarray(u) - reference)))}
                       for n, converged, iterations, u in meshes]}


def check_ours_sec1(meshes=(128, 256)):
    """Our planar cable on docs/benchmarks.rst sec. 1: tip displacement against the 12-digit value."""
    L, side = SEC1["length"], SEC1["side"]
    section = RectangularSection(side, side)
    material = Material(E=SEC1["E"], nu=0.0, rho=7850.0)
    out = []
    for n in meshes:
        mesh = MeshLine1.init_tensor(np.linspace(0.0, L, n + 1))
        e0 = cable_coordinates(mesh, lambda x: (np.outer((1.0, 0.0), x),
                                                np.outer((1.0, 0.0), np.ones_like(x))))
        cable = Cable(mesh, e0, section, material)
        tip_force = 3 * SEC1["E"] * section.second_moments[1] / L**2
        load = cable.point_force(L, (0.0, -tip_force))
        result = solve_static(cable.internal_force_and_tangent, cable.e0,
                              free_coordinates(cable, np.arange(cable.node_size)), load)
        out.append((n, True, result.total_iterations, cable.position(result.e, L) - (L, 0.0)))
    return _sec1_line("ancf_fem", "ElementCableANCF2222", out)


def check_exudyn_sec1(exu, meshes=(128, 256)):
    """Exudyn's default cable on docs/benchmarks.rst sec. 1: its tip against the 12-digit value."""
    L, E, side = SEC1["length"], SEC1["E"], SEC1["side"]
    ea, ei = E * side**2, E * side**4 / 12
    out = []
    for n in meshes:
        container, mbs, tip = build_cantilever(exu, n, 0, L, ea, ei, 3 * ei / L**2,
                                                7850 * side**2)
        converged, iterations = static_solve(exu, mbs)
        out.append((n, converged, iterations,
                    mbs.GetNodeOutput(tip, exu.OutputVariableType.Displacement)[:2]))
    return _sec1_line("exudyn", PEER_ELEMENT, out)


def _bucket(stats, file_end, name):
    """Cumulative seconds of ``name`` in a file ending ``file_end``."""
    return sum(v[3] for (f, _, n), v in stats.items() if f.endswith(file_end) and n == name)


def profile_solve(element="ElementCableANCF2222", n_elements=16, solves=20):
    """cProfile of ``solves`` static solves of one model; the shares of the solve time."""
    body, free, load = build(element, n_elements)
    result = solve_static(body.internal_force_and_tangent, body.e0, free, load)  # warm up
    profile = cProfile.Profile()
    profile.enable()
    for _ in range(solves):
        solve_static(body.internal_force_and_tangent, body.e0, free, load)
    profile.disable()
    stats = pstats.Stats(profile).stats
    total = _bucket(stats, "solvers/static.py", "solve_static")
    buckets = {
        "internal force and tangent (body)": _bucket(stats, "model/bodies/ancf_body.py",
                                                     "internal_force_and_tangent"),
        "stability: inertia of K_ff (start and result)": _bucket(stats, "ancf_fem/stability.py",
                                                                 "inertia"),
        "K_ff = K[free][:, free] (Newton equations)": _bucket(stats, "solvers/static.py",
                                                              "equations"),
        "LU of K_ff (dense or sparse, Newton loop)": _bucket(stats, "solvers/static.py",
                                                             "solve_linear"),
        "round-off floor |K_ff| |e|": _bucket(stats, "solvers/static.py", "_round_off_floor"),
    }
    shares = {name: seconds / total for name, seconds in buckets.items()}
    shares["rest"] = 1.0 - sum(shares.values())
    top = sorted(((v[3], f"{Path(f).parent.name}/{Path(f).name}:{n}") for (f, _, n), v
                  in stats.items()), reverse=True)[1:13]
    return {"profile": element, "n_elements": n_elements, "solves": solves,
            "newton_iterations": result.total_iterations,
            "t_per_solve_profiled_s": total / solves,
            "assembler": type(getattr(body, "assembler", None)).__name__,
            "shares": shares, "top_cumulative": [[name, t / total] for t, name in top],
            "note": "shares of the profiled solve_static time"}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"meshes {QUICK_MESHES}, one run each (under a minute)")
    parser.add_argument("--label", default=None, help="add a 'label' key to every line")
    parser.add_argument("--profile", action="store_true",
                        help="profile our planar cable at the first mesh that reaches 1e-6 L")
    args = parser.parse_args(argv)
    meshes, repeats = (QUICK_MESHES, 1) if args.quick else (MESHES, 3)

    def emit(line):
        if args.label is not None:
            line = {"label": args.label, **line}
        print(json.dumps(line), flush=True)

    exu = load_exudyn()
    for element in ELEMENTS:  # warm up (first calls of scipy and numpy paths), not printed
        run_ours(element, meshes[0], 1)
    if exu is not None:
        run_exudyn(exu, meshes[0], "default", 1)
    rows = []
    for element in ELEMENTS:
        for n in meshes:
            rows.append(run_ours(element, n, repeats))
            emit(rows[-1])
    run_ours("ElementCableANCF2222", meshes[0], 1, loop="compiled")  # warm up, not printed
    for n in meshes:  # the compiled static Newton, its model built in each solve
        rows.append(run_ours("ElementCableANCF2222", n, repeats, loop="compiled"))
        emit(rows[-1])
    emit(check_ours_sec1())
    if exu is None:
        emit(peer_skipped_row())
    else:
        for variant in PEER_VARIANTS:
            for n in meshes:
                rows.append(run_exudyn(exu, n, variant, repeats))
                emit(rows[-1])
        emit(check_exudyn_sec1(exu))
    summary = time_to_error(rows)
    emit(summary)
    if args.profile:
        reach = next(e for e in summary["entries"] if e["code"] == "ancf_fem"
                     and e["element"] == "ElementCableANCF2222")[target_key(1e-6)]
        emit(profile_solve(n_elements=reach["n_elements_first"] or meshes[-1]))


if __name__ == "__main__":
    main()
