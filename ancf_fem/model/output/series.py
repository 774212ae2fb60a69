"""Time series for ParaView that a killed run leaves readable: one VTU per stored state and body,
and a ``.pvd`` index that is a complete XML file after every state.

meshio's XDMF time-series writer completes its file only when it is
closed; here the index on disk is complete after every state, also when the
run is killed (``tests/test_kill.py`` kills a writing run with SIGKILL). The
index grows by one write per state at a constant cost: the new entries and
the closing tags replace the old closing tags in a single small write, so a
killed run leaves the old index or the new one. A reader that opens the
index during that write (ParaView reloading a live run) can see it half
written and must read again; the VTU a killed run was writing is not listed.
"""

import os
import re
import weakref
from pathlib import Path
from xml.etree import ElementTree
from xml.sax.saxutils import quoteattr

import meshio

from ...validation import flag, positive_int
from .vtu import DEFAULT_FIELDS, DRAWABLE, body_drawing, drawn_fields, field_tuple

HEAD = '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
TAIL = "  </Collection>\n</VTKFile>\n"
#: The writers alive in this process, by (folder, name): two would overwrite each other's files.
_WRITERS = weakref.WeakValueDictionary()


class SeriesWriter:
    """Callback ``writer(t, q, v)`` that writes the state of a reduced system into ``folder``.

    ``reduced`` is a :class:`~ancf_fem.model.system.reduced_system.ReducedSystem`;
    every body of :data:`~ancf_fem.model.output.vtu.DRAWABLE` is written as
    :func:`~ancf_fem.model.output.vtu.write_vtu` writes it (beams, planar beams and
    cables as the cells of their sections swept with ``n_subdivisions``
    slices per element, solids as their meshes), with the point data
    ``fields`` (default ``("displacement",)``; the module docstring of
    :mod:`~ancf_fem.model.output.vtu` names them), the velocities of
    ``"velocity"`` from e' = ``reduced.velocities(v, t)``. Bodies without a
    drawing (rigid bodies) are skipped. ``name.pvd`` lists every file
    written so far.

    Each drawn body gets the fields it has (a cable has no tensor
    ``strain``, a beam no fibre ``axial_strain``: a system of both may ask
    for either). The drawings are checked when the writer is built, before
    it touches ``folder``: a body whose section has no ``drawing()`` and a
    field that no drawn body has are refused there, naming them, and not at
    the first stored state.

    A folder that already holds a series of ``name`` (its index or its
    files) is refused, so that no stale file joins the new series, and so is
    a second writer of the same series in this process. ``resume=True``
    continues that series instead, for a run restarted from a checkpoint:
    its numbering goes on, and the states at and after the first time the
    resumed run writes (those the restart computes again) are replaced.
    ``replace=True`` deletes that series (its index and files) and starts
    a new one.
    """

    def __init__(self, reduced, folder, name="state", n_subdivisions=4, resume=False,
                 replace=False, fields=DEFAULT_FIELDS):
        resume, replace = flag("resume", resume), flag("replace", replace)
        if resume and replace:
            raise ValueError("resume, replace: expected at most one of them True, got both")
        if not callable(getattr(reduced, "coordinates", None)) or not hasattr(reduced, "system"):
            raise TypeError(f"reduced: expected a ReducedSystem (system.reduce()), got "
                            f"{type(reduced).__name__}")
        self.reduced, self.name = reduced, str(name)
        if not self.name or re.search(r"[/\\\x00]", self.name):
            raise ValueError(f"name: expected a file name without path separators, got "
                             f"{self.name!r}")
        self.n_subdivisions = positive_int("n_subdivisions", n_subdivisions)
        self.fields = field_tuple(fields)
        drawn = [(k, body) for k, body in enumerate(reduced.system.bodies)
                 if isinstance(body, DRAWABLE)]
        has = {k: drawn_fields(body) for k, body in drawn}
        available = list(dict.fromkeys(name for k, _ in drawn for name in has[k]))
        unknown = [name for name in self.fields if name not in available]
        if drawn and unknown:
            raise ValueError(f"fields: expected names of the fields that a drawn body of reduced "
                             f"has ({', '.join(available)}), got {', '.join(map(repr, unknown))}")
        #: (body index, drawing) of each drawn body, with the fields it has
        self.drawings = [(k, body_drawing(body, n_subdivisions,
                                          tuple(name for name in self.fields if name in has[k]),
                                          f"body {k} of reduced"))
                         for k, body in drawn]
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.index = self.folder / f"{self.name}.pvd"
        key = (str(self.folder.resolve()), self.name)
        if key in _WRITERS and not resume:
            raise ValueError(f"name: expected a series that no other writer of this process "
                             f"writes, got {self.name!r} in {self.folder} (pass resume=True to "
                             "take it over)")
        existing = sorted(self.folder.glob(f"{_glob_escape(self.name)}_*_body*.vtu"))
        if replace:
            for path in existing + [self.index]:
                path.unlink(missing_ok=True)
            existing = []
        if (self.index.exists() or existing) and not resume:
            raise ValueError(f"folder: expected a folder without a series {self.name!r}, got "
                             f"{self.folder} with its "
                             f"{'index' if self.index.exists() else 'files'} (pass resume=True "
                             "to continue it after a restart, or choose another name or folder)")
        _WRITERS[key] = self
        self.entries = _read_index(self.index) if resume and self.index.exists() else []
        self.count = 1 + max((_number(file) for _, _, file in self.entries), default=-1)
        self._first = True  # the first state writes the whole index

    def __call__(self, t, q, v):
        t = float(t)
        if self._first:  # resumed: the restart computes the states from t on again
            for _, _, filename in [entry for entry in self.entries if entry[0] >= t]:
                (self.folder / filename).unlink(missing_ok=True)
            self.entries = [entry for entry in self.entries if entry[0] < t]
        e = self.reduced.coordinates(q, t)
        edot = self.reduced.velocities(v, t) if "velocity" in self.fields else None
        system = self.reduced.system
        new = []
        for k, drawing in self.drawings:
            block = system.block(drawing.body)
            filename = f"{self.name}_{self.count:06d}_body{k}.vtu"
            meshio.write(self.folder / filename,
                         drawing.mesh(e[block], None if edot is None else edot[block]))
            new.append((t, k, filename))
        self.count += 1
        self.entries += new
        if self._first:
            self._write_index()
            self._first = False
        else:
            self._append(new)

    def _write_index(self):
        """The whole index, atomically (at this writer's first state)."""
        temporary = self.index.with_suffix(".pvd.tmp")
        temporary.write_text(HEAD + "".join(_line(*entry) for entry in self.entries) + TAIL)
        os.replace(temporary, self.index)

    def _append(self, entries):
        """The new entries and the closing tags over the old closing tags, in one write."""
        data = ("".join(_line(*entry) for entry in entries) + TAIL).encode()
        descriptor = os.open(self.index, os.O_WRONLY)
        try:
            os.pwrite(descriptor, data, os.fstat(descriptor).st_size - len(TAIL))
        finally:
            os.close(descriptor)


def _line(t, part, filename):
    """The index entry of one file (attribute values escaped: a name may hold & or <)."""
    return (f"    <DataSet timestep={quoteattr(repr(t))} part=\"{part}\" "
            f"file={quoteattr(filename)}/>\n")


def _number(filename):
    """The state number of a file name ``<name>_<number>_body<k>.vtu``."""
    return int(filename.rsplit("_body", 1)[0].rsplit("_", 1)[1])


def _glob_escape(name):
    """``name`` with the characters that glob reads as patterns escaped."""
    return re.sub(r"([\[\]*?])", r"[\1]", name)


def _read_index(path):
    """The (t, part, file) entries of an index written by :class:`SeriesWriter`."""
    root = ElementTree.parse(path).getroot()
    return [(float(node.get("timestep")), int(node.get("part")), node.get("file"))
            for node in root.iter("DataSet")]
