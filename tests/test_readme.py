"""The README's user script runs as printed."""

import re
from pathlib import Path

import numpy as np

from ancf_fem.elastica import elastica_tip_load

README = Path(__file__).parents[1] / "README.md"


def run_readme_script(heading):
    """Run the python block under ``## heading`` (at most 13 lines); return its namespace."""
    script = re.search(rf"## {heading}\s+```python\n(.*?)```", README.read_text(), re.S).group(1)
    assert len(script.strip().splitlines()) <= 13
    namespace = {}
    exec(compile(script, str(README), "exec"), namespace)
    return namespace


def test_readme_user_script_runs(capsys):
    namespace = run_readme_script("A static analysis in ten lines")
    beam = namespace["beam"]
    tip = beam.position(namespace["result"].e, 1.0)
    k = 500.0 / (beam.material.E * beam.section.second_moments[1])  # P L^2 / EI = 2.86
    exact = elastica_tip_load(k)
    # 32 elements, L/h = 100: the demo table gives ~2e-4 L at k = 3 (measured here 2.6e-5 L).
    np.testing.assert_allclose(tip, [1 - exact.tip_shortening, -exact.tip_deflection, 0.0],
                               atol=1e-3)
    assert "accepted load 1" in capsys.readouterr().out
    assert namespace["result"].stability.stable


def test_readme_pendulum_script_runs(capsys):
    namespace = run_readme_script("A flexible pendulum in ten lines")
    result, pendulum, beam = namespace["result"], namespace["pendulum"], namespace["beam"]
    assert result.success and result.t[-1] == 1.0
    e = pendulum.coordinates(result.q[-1], 1.0)
    np.testing.assert_array_equal(beam.position(e, 0.0), 0.0)  # the eliminated pin, exactly
    energy = sum(result.energies[name] for name in ("kinetic", "gravitational", "strain"))
    m, g, L = 5540.0 * 0.0018 * 1.2, 9.81, 1.2
    # Released at rest with the pin as datum: E(0) = 0; rho_inf = 0.8 at h = 4e-3 dissipates
    # a little (measured max |E - E(0)| = 6.3e-3 m g L / 2).
    assert abs(energy[0]) < 1e-15 * m * g * L and np.abs(energy).max() < 1e-2 * m * g * L / 2
    assert "[" in capsys.readouterr().out
