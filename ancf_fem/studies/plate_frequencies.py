"""The simply supported square plate of 3443's (:class:`~ancf_fem.model.bodies.plate_brick.Plate`).

Its lowest frequencies over mesh series and its thickness modes, against
closed forms: rows of mesh, coordinates, result, error against the
reference, observed order, seconds.

**The plate** (side a = 1, steel E = 2.1e11, nu = 0.3, rho = 7850) at
a/h = 100 and 10 (:func:`square_plate`, :func:`frequency_series`,
:data:`FREQUENCY_CASES`): the lowest frequencies of
:func:`~ancf_fem.solvers.modal.modal_analysis` on the reduced system against
Kirchhoff's omega_mn = pi^2 (m^2 + n^2) sqrt(D / (rho h)) / a^2,
D = E h^3 / (12 (1 - nu^2)) (:func:`kirchhoff_frequency`) and Mindlin's
closed form (:func:`mindlin_frequencies`). The supports fix, on the edges
x1 = 0 and a, the y and z components of r, r_x2 and r_x3, and on the edges
x2 = 0 and a the x and z components of r, r_x1 and r_x3
(:data:`SIMPLE_SUPPORT`): the whole edge face keeps its tangential and
transverse positions through the thickness, the diaphragm (hard) simple
support w = 0, tangential rotation 0, normal moment free; the slope normal
to the edge (r_x1 on x1 = const) and the normal in-plane displacement are
free.

What the 3443 converges to. Its position field through the thickness is
r(x1, x2) + x3 r_x3(x1, x2), r_x3 bilinear: a Mindlin plate with a director
that may stretch, whose energy differs from the plate theories' in these
ways, measured in the series:

* Poisson thickness locking of the plain St. Venant-Kirchhoff law
  (``elasticity="svk"``): E33 is constant through the thickness, so bending
  (E11 linear in x3) cannot contract the thickness linearly as plane stress
  needs; the bending stiffness is D* = (lambda + 2 mu) h^3 / 12 instead of
  D, D* / D = (1 - nu)^2 / (1 - 2 nu): 1.2250, the frequencies x 1.1068 at
  nu = 0.3, on every mesh. The Plate's default split (``"ecm"``,
  :func:`~ancf_fem.forms.plate_enhanced_continuum`: plane stress in the
  mid-surface) bends with D; at nu = 0 (the strip) the two laws are one;
* the transverse shear is constant through the thickness, G h without a
  shear factor (kappa^2 = 1), in both laws;
* shear locking of the plate in bending: the slopes of the Adini
  mid-surface are quadratic in an element where r_x3 is bilinear, so the
  thin plate stores a spurious shear energy of relative order (l / h)^2
  (l / a)^2, l the element length: errors of order l^4 / h^2 on coarse
  meshes, O(l^2) once l is of the order of h (measured orders 4.0, 3.6,
  3.0 at a/h = 100, 2.4, 2.1, 2.0 at a/h = 10, both laws); the linear strip
  is free of it (:mod:`~ancf_fem.studies.plate_strip`, which also has the
  strip's locking in large rotations and the nodal thickness strain that
  relieves it).

So the frequencies converge to those of that plate, the "continuum limit"
(:func:`continuum_limit_frequencies`: Mindlin's closed form with D or D*,
kappa^2 = 1, and the director stretch coupled to the membrane), against
which the rows give the observed orders; its differences to Kirchhoff and
Mindlin are the model's. Its thickness modes (the director r_x3 tilting:
thickness-shear and twist; stretching: thickness-stretch) are identified by
the kinetic energy of the mode (:func:`mode_kinds`) and compared with their
closed forms in :func:`thickness_modes`.

The supports take the nodes of the edges from
:func:`~ancf_fem.studies.plate_strip.edge_nodes`.
``benchmarks/bench_plates.py`` prints the rows as JSON lines, the report's
plate sections (:mod:`~ancf_fem.studies.report_plates`) tabulate them;
docs/howto/plates.md has the measured tables.
"""

import time

import numpy as np
from scipy.linalg import eigh
from skfem import MeshQuad

from ..model.bodies.plate_brick import Plate
from ..model.geometry import flat_coordinates
from ..model.material import Material
from ..model.output.mode_shapes import mode_coordinates
from ..model.system.system import System
from ..solvers.modal import modal_analysis
from ..validation import positive, positive_int
from .harness import observed_orders
from .plate_strip import edge_nodes

__all__ = ["FAMILIES", "FREQUENCY_CASES", "MINDLIN_SHEAR_FACTOR", "PLATE_MATERIAL",
           "PLATE_MESHES", "QUICK_MESHES", "SHARES", "SIDE", "SIMPLE_SUPPORT",
           "continuum_limit_frequencies", "frequency_series", "kirchhoff_frequency",
           "mindlin_frequencies", "mindlin_reference", "mode_families", "mode_kinds",
           "square_plate", "thickness_modes"]

#: The square plate: side, material, meshes n x n.
SIDE = 1.0
PLATE_MATERIAL = Material(E=2.1e11, nu=0.3, rho=7850.0)
PLATE_MESHES = (4, 8, 16, 32)
#: The short series (the benchmark's and the report's quick mode).
QUICK_MESHES = (4, 8)
#: (a/h, the Plate's elasticity) of the frequency series: thin and thick, both laws.
FREQUENCY_CASES = ((100.0, "svk"), (10.0, "svk"), (100.0, "ecm"), (10.0, "ecm"))
#: Mindlin's shear factor (Mindlin 1951: the exact thickness-shear frequency).
MINDLIN_SHEAR_FACTOR = np.pi**2 / 12
#: Mode families {(m, n), (n, m)} of the rows (m <= n), lowest first in Kirchhoff's order.
FAMILIES = ((1, 1), (1, 2), (2, 2), (1, 3))
#: Nodal coordinates fixed on the edges x_j = const (j = 0: x1, 1: x2): (nodal vector, components).
SIMPLE_SUPPORT = {0: (("r", "yz"), ("r_x2", "yz"), ("r_x3", "yz")),
                  1: (("r", "xz"), ("r_x1", "xz"), ("r_x3", "xz"))}
#: Kinetic energy shares of a mode (:func:`mode_kinds`): their nodal vectors and components.
SHARES = {"flexural": (("r", "r_x1", "r_x2"), "z"), "in-plane": (("r", "r_x1", "r_x2"), "xy"),
          "thickness-shear": (("r_x3",), "xy"), "thickness-stretch": (("r_x3",), "z")}


# The square plate: closed forms -----------------------------------------------------------------

def _lame(material):
    E, nu = material.E, material.nu
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def kirchhoff_frequency(m, n, side, thickness, material):
    """omega_mn = pi^2 (m^2 + n^2) sqrt(D / (rho h)) / a^2 of the simply supported square
    Kirchhoff plate, D = E h^3 / (12 (1 - nu^2)) (A. W. Leissa, Vibration of Plates, NASA
    SP-160, 1969, ch. 4)."""
    D = material.E * thickness**3 / (12 * (1 - material.nu**2))
    return np.pi**2 * (m**2 + n**2) * np.sqrt(D / (material.rho * thickness)) / side**2


def mindlin_frequencies(m, n, side, thickness, rho, bending, shear, shear_factor):
    """(flexural, thickness-shear, thickness-twist) omega of the simply supported Mindlin plate.

    R. D. Mindlin, Influence of rotatory inertia and shear on flexural motions
    of isotropic, elastic plates, J. Appl. Mech. 18 (1951) 31-38; the simply
    supported rectangle: R. D. Mindlin, A. Schacknow and H. Deresiewicz,
    Flexural vibrations of rectangular plates, J. Appl. Mech. 23 (1956)
    430-436. With w = W sin(alpha x) sin(beta y), the rotations psi along
    the gradient of that (irrotational, amplitude Phi) and normal to it
    (rotational, Psi), alpha = m pi / a, beta = n pi / a, k = alpha^2 + beta^2,
    the plate equations separate into::

        [kappa^2 G h k        kappa^2 G h sqrt(k)   ] [W  ]          [rho h       0         ] [W  ]
        [kappa^2 G h sqrt(k)  D k + kappa^2 G h     ] [Phi] = omega^2 [0     rho h^3 / 12  ] [Phi]

        (mu h^3 / 12 k + kappa^2 G h) Psi = omega^2 rho h^3 / 12 Psi

    (the lower root flexural, the upper thickness-shear; the last the
    thickness-twist, mu h^3 / 12 = D (1 - nu) / 2 for a Kirchhoff D).
    ``bending`` is D, ``shear`` G (= mu), ``shear_factor`` kappa^2.
    """
    k = (m**2 + n**2) * (np.pi / side) ** 2
    s = shear_factor * shear * thickness
    rotary = rho * thickness**3 / 12
    K = np.array([[s * k, s * np.sqrt(k)], [s * np.sqrt(k), bending * k + s]])
    flexural, thickness_shear = np.sqrt(eigh(K, np.diag([rho * thickness, rotary]),
                                             eigvals_only=True))
    twist = np.sqrt((shear * thickness**3 / 12 * k + s) / rotary)
    return float(flexural), float(thickness_shear), float(twist)


def mindlin_reference(m, n, side, thickness, material, shear_factor=MINDLIN_SHEAR_FACTOR):
    """Mindlin's flexural omega_mn with the plate's D = E h^3 / (12 (1 - nu^2)), G and kappa^2."""
    D = material.E * thickness**3 / (12 * (1 - material.nu**2))
    return mindlin_frequencies(m, n, side, thickness, material.rho, D, material.shear_modulus,
                               shear_factor)[0]


def continuum_limit_frequencies(m, n, side, thickness, material, elasticity="ecm"):
    """The omega of wave (m, n) of the plate that the 3443 with ``elasticity`` converges to.

    Antisymmetric through the thickness (w, the tilt of r_x3):
    :func:`mindlin_frequencies` with G = mu, kappa^2 = 1 and the bending
    stiffness D = E h^3 / (12 (1 - nu^2)) (``"ecm"``: plane stress in the
    mid-surface) or D* = (lambda + 2 mu) h^3 / 12 (``"svk"``: Poisson
    thickness locking); keys ``flexural``, ``thickness-shear``,
    ``thickness-twist``.
    Symmetric (m, n >= 1; keys ``in-plane`` (two roots) and
    ``thickness-stretch``): the mid-surface displacements u = U cos(alpha x)
    sin(beta y), v = V sin(alpha x) cos(beta y) and the stretch
    s = |r_x3| - 1 = S sin(alpha x) sin(beta y), with the energy per area
    h (lambda / 2 (u_x + v_y + s)^2 + mu (u_x^2 + v_y^2 + s^2 + (u_y + v_x)^2 / 2))
    + mu h^3 / 24 |grad s|^2 (the shear x3 grad s / 2) and the kinetic energy
    of rho h (u'^2 + v'^2) + rho h^3 / 12 s'^2: with c = (-alpha, -beta, 1),
    K = h lambda c c^T + h mu [[2 alpha^2 + beta^2, alpha beta, 0],
    [alpha beta, alpha^2 + 2 beta^2, 0], [0, 0, 2]] + mu h^3 k / 12 e_3 e_3^T,
    M = diag(rho h, rho h, rho h^3 / 12); the root whose mode is mostly S is
    the thickness-stretch. Both laws give this symmetric part: the split of
    ``"ecm"`` is the isotropic law for strains constant through the
    thickness, and its shear of x3 grad s is G's.
    """
    lam, mu = _lame(material)
    h, rho = thickness, material.rho
    bending = {"ecm": material.E / (1 - material.nu**2), "svk": lam + 2 * mu}
    if elasticity not in bending:
        raise ValueError(f"elasticity: expected one of {tuple(bending)}, got {elasticity!r}")
    flexural, shear, twist = mindlin_frequencies(m, n, side, h, rho,
                                                 bending[elasticity] * h**3 / 12, mu, 1.0)
    out = {"flexural": flexural, "thickness-shear": shear, "thickness-twist": twist}
    if m >= 1 and n >= 1:
        alpha, beta = m * np.pi / side, n * np.pi / side
        c = np.array([-alpha, -beta, 1.0])
        K = h * lam * np.outer(c, c) + h * mu * np.array(
            [[2 * alpha**2 + beta**2, alpha * beta, 0.0],
             [alpha * beta, alpha**2 + 2 * beta**2, 0.0], [0.0, 0.0, 2.0]])
        K[2, 2] += mu * h**3 * (alpha**2 + beta**2) / 12
        M = np.diag([rho * h, rho * h, rho * h**3 / 12])
        values, vectors = eigh(K, M)
        stretch = int(np.argmax(vectors[2] ** 2 * M[2, 2]))
        out["thickness-stretch"] = float(np.sqrt(values[stretch]))
        out["in-plane"] = tuple(float(x) for x in np.sqrt(np.delete(values, stretch)))
    return out


# The square plate: the model and its modes ---------------------------------------------------

def _offsets(plate, vectors, components):
    """Offsets in a node's coordinates of the ``components`` ("xyz") of the nodal ``vectors``."""
    return [plate.dim * plate.nodal_vectors.index(v) + "xyz".index(c)
            for v in vectors for c in components]


def square_plate(n_elements, slenderness, material=PLATE_MATERIAL, **options):
    """(system, plate): the square a = 1, h = a / ``slenderness``, n x n 3443's, simply supported.

    The supports fix :data:`SIMPLE_SUPPORT` on the four edges (the corner
    nodes take both sets), eliminated in the reduced system; ``options``
    the Plate's (``elasticity``, ``thickness_strain``).
    """
    n = positive_int("n_elements", n_elements)
    mesh = MeshQuad.init_tensor(*(np.linspace(0.0, SIDE, n + 1),) * 2)
    plate = Plate(mesh, flat_coordinates(mesh), SIDE / positive("slenderness", slenderness),
                  material, **options)
    fixed = set()
    for axis, supported in SIMPLE_SUPPORT.items():
        offsets = [o for v, c in supported for o in _offsets(plate, (v,), c)]
        for value in (0.0, SIDE):
            for node in edge_nodes(plate, axis, value):
                fixed.update(plate.node_size * int(node) + np.array(offsets))
    system = System()
    system.add(plate)
    system.fix(plate, np.array(sorted(fixed)))
    return system, plate


def mode_kinds(reduced, plate, result):
    """Kinetic energy shares (k, 4) of each mode and its kind (k,), :data:`SHARES` order.

    The plate's mass matrix is Ms (x) I3 and has no terms between r_x3 and
    the mid-surface vectors (int x3 dx3 = 0), so phi^T M phi splits exactly
    into the mid-surface's transverse (``flexural``) and in-plane motion and
    the director's tilt (``thickness-shear``) and stretch
    (``thickness-stretch``); a mode's kind is its largest share. About the
    flat plate the antisymmetric (w, tilt) and the symmetric (in-plane,
    stretch) motions do not couple, so each mode has shares in one pair only.
    """
    M = plate.mass_matrix()
    block = reduced.system.block(plate)
    masks = []
    for vectors, components in SHARES.values():
        mask = np.zeros(plate.n_dofs, dtype=bool)
        mask[(plate.node_size * np.arange(plate.n_nodes)[:, None]
              + _offsets(plate, vectors, components)).ravel()] = True
        masks.append(mask)
    shares = []
    for i in range(result.mode_shapes.shape[1]):
        phi = mode_coordinates(reduced, result, i)[block]
        parts = [np.where(mask, phi, 0.0) for mask in masks]
        shares.append([part @ (M @ part) for part in parts])
    shares = np.array(shares) / np.sum(shares, axis=1, keepdims=True)
    return shares, np.array(list(SHARES))[np.argmax(shares, axis=1)]


def mode_families(reduced, plate, result, kinds):
    """The wave family (m, n), m <= n, of each flexural mode (None for the other kinds).

    On the uniform n x n mesh of :func:`square_plate` (n from its first
    element) the nodal transverse positions w_j are projected on sin(m pi x / a)
    sin(n pi y / a) at the nodes for 1 <= m, n < n_elements (orthogonal on the
    grid: the discrete sine transform); the family {(m, n), (n, m)} with the
    largest sum of squared coefficients (a degenerate pair mixes the two).
    """
    p = plate.mesh.p
    n = int(round(SIDE / plate.mapping.lengths[0, 0]))
    waves = np.arange(1, n)
    basis = np.sin(np.pi * waves[:, None] * p[0] / SIDE)[:, None] * np.sin(
        np.pi * waves[:, None] * p[1] / SIDE)[None]  # (m, n, node)
    z = plate.node_size * np.arange(plate.n_nodes) + 2
    block = reduced.system.block(plate)
    families = []
    for i, kind in enumerate(kinds):
        if kind != "flexural":
            families.append(None)
            continue
        c = np.einsum("mnj,j->mn", basis, mode_coordinates(reduced, result, i)[block][z]) ** 2
        c = np.triu(c + c.T - np.diag(np.diag(c)))
        m, k = np.unravel_index(np.argmax(c), c.shape)
        families.append((int(waves[m]), int(waves[k])))
    return families


def frequency_series(slenderness, meshes=PLATE_MESHES, material=PLATE_MATERIAL, n_modes=16,
                     **options):
    """The lowest omega of each of :data:`FAMILIES` on n x n meshes of the simply supported square.

    One row per mesh and family: ``slenderness``, ``nu``, ``elasticity`` and
    ``thickness_strain`` (the Plate's, ``options`` of :func:`square_plate`),
    ``mesh``, ``n_dofs``, ``n_free``, ``family``, ``omega`` [rad/s] (the
    lowest flexural mode of the family among the ``n_modes`` lowest modes;
    None if it is not among them), ``kirchhoff``, ``mindlin`` (kappa^2 = pi^2 / 12) and ``limit``
    (:func:`continuum_limit_frequencies`), the relative errors against each,
    the observed ``order`` of the error against the limit, the eigensolver's
    ``method`` and the seconds of building (with the reduction) and of the
    modal analysis.
    """
    slenderness = positive("slenderness", slenderness)
    h = SIDE / slenderness
    rows = []
    for n in meshes:
        start = time.perf_counter()
        system, plate = square_plate(n, slenderness, material, **options)
        reduced = system.reduce()
        built = time.perf_counter()
        result = modal_analysis(reduced, reduced.q0, min(n_modes, reduced.n_coordinates - 1))
        solved = time.perf_counter()
        kinds = mode_kinds(reduced, plate, result)[1]
        families = mode_families(reduced, plate, result, kinds)
        for family in FAMILIES:
            found = [w for w, f in zip(result.angular_frequencies, families) if f == family]
            omega = float(found[0]) if found else None
            references = {"kirchhoff": kirchhoff_frequency(*family, SIDE, h, material),
                          "mindlin": mindlin_reference(*family, SIDE, h, material),
                          "limit": continuum_limit_frequencies(*family, SIDE, h, material,
                                                               plate.elasticity)["flexural"]}
            row = {"slenderness": slenderness, "nu": material.nu, "elasticity": plate.elasticity,
                   "thickness_strain": plate.thickness_strain,
                   "mesh": [int(n), int(n)],
                   "n_dofs": int(plate.n_dofs), "n_free": int(reduced.n_coordinates),
                   "family": list(family), "omega": omega, **references}
            for name, value in references.items():
                row[f"error_{name}"] = None if omega is None else omega / value - 1
            row.update({"method": result.method, "t_build_s": built - start,
                        "t_modal_s": solved - built})
            rows.append(row)
    for family in FAMILIES:
        own = [row for row in rows if row["family"] == list(family)]
        errors = [abs(row["error_limit"]) if row["omega"] is not None else np.nan for row in own]
        orders = observed_orders(errors, [1.0 / row["mesh"][0] for row in own])
        for row, order in zip(own, orders):
            row["order"] = float(order)
    return rows


def thickness_modes(n_elements, slenderness, material=PLATE_MATERIAL, **options):
    """Every mode of an n x n plate (dense), the lowest of each kind against its closed form.

    Returns a list of rows: ``kind`` (:func:`mode_kinds`), ``omega`` (the
    lowest mode of that kind), its ``shares``, the closed form ``exact`` of
    the lowest wave of that branch of :func:`continuum_limit_frequencies`
    (flexural (1, 1); thickness-shear: the twist (1, 0) and (0, 1); in-plane:
    the shear wave (0, 1), omega = pi sqrt(mu / rho) / a; thickness-stretch:
    (1, 1)) with its ``wave`` and ``branch``, the relative ``error``, and
    ``count``, the number of modes of that kind.
    """
    h = SIDE / positive("slenderness", slenderness)
    system, plate = square_plate(n_elements, slenderness, material, **options)
    reduced = system.reduce()
    result = modal_analysis(reduced, reduced.q0, reduced.n_coordinates, method="dense")
    shares, kinds = mode_kinds(reduced, plate, result)
    limit = continuum_limit_frequencies(1, 1, SIDE, h, material, plate.elasticity)
    _, mu = _lame(material)
    exact = {"flexural": ((1, 1), "flexural", limit["flexural"]),
             "thickness-shear": ((1, 0), "thickness-twist", continuum_limit_frequencies(
                 1, 0, SIDE, h, material, plate.elasticity)["thickness-twist"]),
             "in-plane": ((0, 1), "in-plane shear", np.pi * np.sqrt(mu / material.rho) / SIDE),
             "thickness-stretch": ((1, 1), "thickness-stretch", limit["thickness-stretch"])}
    rows = []
    for kind, (wave, branch, value) in exact.items():
        which = np.flatnonzero(kinds == kind)
        omega = float(result.angular_frequencies[which[0]]) if which.size else None
        rows.append({"slenderness": float(slenderness), "elasticity": plate.elasticity,
                     "thickness_strain": plate.thickness_strain,
                     "mesh": [int(n_elements)] * 2,
                     "kind": kind, "count": int(which.size), "omega": omega,
                     "shares": None if omega is None else [float(s) for s in shares[which[0]]],
                     "wave": list(wave), "branch": branch, "exact": float(value),
                     "error": None if omega is None else omega / value - 1})
    return rows
