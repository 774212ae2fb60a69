"""Constraints kept with multipliers: the compiled step loop against the Python loop.

A chain of N rigid boxes (mass 1 kg, 0.5 m x 0.05 m x 0.05 m, reference point at
one end), box k along +x from (k L, 0, 0), joined end to end by revolute joints
about z and hinged to the ground at the origin, released at rest from the
horizontal under gravity -y. Each box keeps its six orthonormality constraints
with multipliers; the joints are eliminated (``joints="eliminated"``) or kept
with multipliers too (``"kept"``). Generalized-alpha rho_inf = 0.8, h = 2e-3 s,
over 0.5 s, modified Newton. Prints one JSON object per (N, joints, loop):
``n_dofs`` (independent coordinates), ``multipliers``, ``t_s`` (median of
interleaved repeats, every 50th state stored), ``s_per_step``,
``newton_iterations``, ``factorizations``, ``compile_s`` (the first, unreported
run's time minus the median: loading the cached loop in this process),
``ratio_to_python`` (wall time over the Python loop's in the same run) and
``max_q_difference`` (to the Python loop's end state).

    python benchmarks/bench_multipliers.py [--quick]

``--quick``: N = 4 only, 3 repeats.
"""

import argparse
import json
import statistics
import time

import numpy as np

from ancf_fem import System
from ancf_fem.model.bodies.rigid_body import RigidBody
from ancf_fem.solvers import Scheme, integrate

LENGTH, WIDTH, MASS = 0.5, 0.05, 1.0
INERTIA = MASS / 12 * np.diag([2 * WIDTH**2, LENGTH**2 + WIDTH**2, LENGTH**2 + WIDTH**2])
T_END, H = 0.5, 2e-3


def chain(n_links, eliminate):
    """The reduced system of the chain (module docstring)."""
    system = System(gravity=(0.0, -9.81, 0.0))
    boxes = [system.add(RigidBody(MASS, INERTIA, position=(k * LENGTH, 0.0, 0.0),
                                  centre_of_mass=(LENGTH / 2, 0.0, 0.0)))
             for k in range(n_links)]
    axis = (0.0, 0.0, 1.0)
    system.revolute((boxes[0], (0.0, 0.0, 0.0)), (0.0, 0.0, 0.0), axis, name="hinge",
                    eliminate=eliminate)
    for k, (box, following) in enumerate(zip(boxes, boxes[1:])):
        system.revolute((box, (LENGTH, 0.0, 0.0)), (following, (0.0, 0.0, 0.0)), axis,
                        name=f"pin {k + 1}", eliminate=eliminate)
    return system.reduce()


def rows(n_links, eliminate, repeats):
    """The two rows (compiled, Python) of one chain."""
    reduced = chain(n_links, eliminate)
    q0, v0 = reduced.initial_state()

    def run(loop):
        start = time.perf_counter()
        result = integrate(reduced, q0, v0, T_END, H, scheme=Scheme.generalized_alpha(0.8),
                           newton="modified", store_every=50, progress=False, loop=loop)
        if not result.success:
            raise RuntimeError(f"{n_links} links, {loop} loop: {result.message}")
        return time.perf_counter() - start, result

    first = {loop: run(loop)[0] for loop in ("compiled", "python")}
    times, results = {"compiled": [], "python": []}, {}
    for _ in range(repeats):
        for loop in times:
            seconds, results[loop] = run(loop)
            times[loop].append(seconds)
    medians = {loop: statistics.median(values) for loop, values in times.items()}
    out = []
    for loop, result in results.items():
        out.append({"name": "rigid_chain", "links": n_links,
                    "joints": "eliminated" if eliminate else "kept", "loop": result.loop,
                    "n_dofs": reduced.n_coordinates, "multipliers": reduced.n_constraints,
                    "t_s": medians[loop], "s_per_step": medians[loop] / result.n_steps,
                    "newton_iterations": result.newton_iterations,
                    "factorizations": result.factorizations,
                    "compile_s": first[loop] - medians[loop],
                    "ratio_to_python": medians[loop] / medians["python"],
                    "max_q_difference": float(np.abs(result.q[-1]
                                                     - results["python"].q[-1]).max())})
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="N = 4 only, 3 repeats")
    args = parser.parse_args()
    sizes, repeats = ((4,), 3) if args.quick else ((4, 16), 5)
    for n_links in sizes:
        for eliminate in (True, False):
            for row in rows(n_links, eliminate, repeats):
                print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
