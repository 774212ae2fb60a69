"""The code blocks of the documentation's pages run as printed, and compute what they say."""

import re
import sys
from pathlib import Path

import numpy as np
import pytest

DOCS = Path(__file__).parents[1] / "docs"
MARKDOWN = r"```python\n(.*?)```"
PAGES = {"howto/initial_velocities.md": MARKDOWN, "howto/solids.md": MARKDOWN,
         "howto/static.md": MARKDOWN, "howto/systems.md": MARKDOWN, "howto/shells.md": MARKDOWN,
         "getting_started.rst": r"\.\. code-block:: python\n\n(.*?)\n\n(?=\S)"}


def run_blocks(page, shared=True):
    """Run the code blocks of ``page`` in order; return their namespaces (one, if ``shared``:
    a page's later blocks continue its first; otherwise each block stands alone)."""
    blocks = re.findall(PAGES[page], (DOCS / page).read_text(), re.S)
    assert blocks, f"no code block found in {page}"
    namespaces = [{}]
    for k, block in enumerate(blocks):
        if k and not shared:
            namespaces.append({})
        exec(compile(re.sub(r"(?m)^   ", "", block), f"docs/{page}", "exec"), namespaces[-1])
    return namespaces


@pytest.mark.parametrize("page", sorted(set(PAGES) - {"howto/systems.md"}))
def test_the_code_blocks_of_a_page_run(page):
    for namespace in run_blocks(page):
        if "result" in namespace and hasattr(namespace["result"], "success"):
            assert namespace["result"].success


def test_the_systems_page_computes_what_it_says(capsys):
    sys.path.insert(0, str(Path(__file__).parents[1] / "demos"))
    import slider_crank
    pendulum_block, crank_block = run_blocks("howto/systems.md", shared=False)
    result, pendulum, beam = (pendulum_block[name] for name in ("result", "pendulum", "beam"))
    assert result.success and result.t[-1] == 1.0
    e = pendulum.coordinates(result.q[-1], 1.0)
    np.testing.assert_array_equal(beam.position(e, 0.0), 0.0)  # the eliminated pin, exactly
    energy = sum(result.energies[name] for name in ("kinetic", "gravitational", "strain"))
    m, g, L = 5540.0 * 0.0018 * 1.2, 9.81, 1.2
    # Released at rest with the pin as datum: E(0) = 0; rho_inf = 0.8 at h = 4e-3 dissipates
    # a little (measured max |E - E(0)| = 6.3e-3 m g L / 2).
    assert abs(energy[0]) < 1e-15 * m * g * L and np.abs(energy).max() < 1e-2 * m * g * L / 2
    assert crank_block["mechanism"].report["independent_coordinates"] == 97
    # The demo's quasi-static estimate of the midpoint deflection from the rigid kinematics
    # (1.55e-3 m at its peaks) and the block's largest deflection over a revolution at full
    # speed (measured 1.530e-3 m, 0.99 of it; the rest is a free vibration left by the ramp).
    estimate = np.abs(slider_crank.quasi_static_deflection(np.linspace(0, 2 * np.pi, 721))).max()
    peak = np.abs(crank_block["deflection"][crank_block["result"].t >= crank_block["T"]]).max()
    assert peak == pytest.approx(estimate, rel=0.05)


def test_the_shells_page_builds_the_roof_it_says():
    (namespace,) = run_blocks("howto/shells.md")
    assert namespace["roof"].n_dofs == 729
    assert namespace["shell"].n_dofs == 486
