"""The studies run from an installed package: ancf_fem.studies imports nothing from demos/ or
benchmarks/ (DESIGN.md's layers: demos, benchmarks, tests -> ancf_fem.studies), and the
packaging ships every subpackage."""

import ast
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import ancf_fem
import ancf_fem.studies

ROOT = Path(__file__).parents[1]
STUDIES = Path(ancf_fem.studies.__file__).parent
#: The top-level names a script of demos/ or benchmarks/ is imported as (their folders on sys.path).
SCRIPTS = {"demos", "benchmarks", *(path.stem for folder in ("demos", "benchmarks")
                                    for path in (ROOT / folder).glob("*.py"))}


def _sources():
    return sorted(STUDIES.rglob("*.py"))


def test_the_scripts_are_found():
    assert {"pendulum", "spin_up", "roll_up", "cantilever", "bench_cantilever"} <= SCRIPTS
    assert STUDIES / "scenes" / "pendulum.py" in _sources()


@pytest.mark.parametrize("path", _sources(), ids=lambda path: str(path.relative_to(STUDIES)))
def test_studies_import_no_script_of_demos_or_benchmarks(path):
    """No absolute import of a script's name, no sys.path edits, no loading of files by path."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names = [node.module]
        else:
            names = []
        for name in names:
            assert name.split(".")[0] not in SCRIPTS, (path.name, node.lineno, name)
        if isinstance(node, ast.Attribute):
            assert node.attr not in ("spec_from_file_location", "run_path"), (path.name,
                                                                                 node.lineno)
            assert not (node.attr == "path" and isinstance(node.value, ast.Name)
                        and node.value.id == "sys"), (path.name, node.lineno, "sys.path")


def test_the_report_imports_without_the_source_tree(tmp_path):
    """In a fresh interpreter outside the repository, with neither demos/ nor benchmarks/ on
    sys.path, the report and its hooks import, and no script module gets loaded."""
    code = ("import sys\n"
            "import ancf_fem.studies.report, ancf_fem.studies.peers, ancf_fem.studies.dynamics\n"
            f"scripts = {sorted(SCRIPTS)!r}\n"
            "assert not [p for p in sys.path if p.rstrip('/').endswith(('demos', 'benchmarks'))]\n"
            "print(sorted(set(scripts) & set(sys.modules)))\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                          text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_every_subpackage_is_packaged():
    """pyproject.toml lists its packages explicitly: each folder of ancf_fem with an __init__.py
    (and the mapped ancf_fem.forms) must be among them, or `pip install .` leaves it out."""
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    package = Path(ancf_fem.__file__).parent
    found = {".".join(("ancf_fem", *init.parent.relative_to(package).parts))
             for init in package.rglob("__init__.py")}
    assert found - listed == set()
