"""The scalar shape functions of the ANCF plate 3443 and brick 3843: nodal interpolation,
derivatives, completeness, Chrono's mass matrices, conformity across shared edges and faces."""

import itertools

import numpy as np
import pytest
from skfem import MeshHex, MeshQuad
from skfem.refdom import RefQuad

from ancf_fem.elements import ElementBrickANCF3843, ElementPlateANCF3443

from conftest import DATA

PLATE, BRICK = ElementPlateANCF3443(), ElementBrickANCF3843()
ELEMENTS = {"3443": PLATE, "3843": BRICK}
#: Chrono's unit-test elements: fixture prefix and the corners of its nodes A, B, C, ... in order.
CHRONO = {"3443": ("UT_ANCFShell_3443", ((0, 0), (1, 0), (1, 1), (0, 1))),
          "3843": ("UT_ANCFBrick_3843", ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
                                         (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)))}
THICKNESS = 0.01


def random_sizes(rng, element, n_elements=3):
    return rng.uniform(0.3, 3.0, (n_elements, element.dim))


def random_points(rng, element, n_points=50):
    """Local points: xi in [0, 1]^k, the plate's x3 in [-h/2, h/2]."""
    X = rng.uniform(0.0, 1.0, (3, n_points))
    X[element.dim:] = THICKNESS * (X[element.dim:] - 0.5)
    return X


def corner_points(element):
    """The nodes as local points (3, n_nodes): the plate's at x3 = 0."""
    corners = np.zeros((3, len(element.nodes)))
    corners[:element.dim] = np.array(element.nodes).T
    return corners


def physical(origin, sizes, X):
    """Points x (3, t, q) of the local points X (3, q) in elements at ``origin`` (t, 3)."""
    extents = np.ones((3, len(sizes)))
    extents[:sizes.shape[1]] = sizes.T
    return origin.T[:, :, None] + extents[:, :, None] * X[:, None]


def evaluate(element, X, sizes):
    """All functions: values (n, t, q) and derivatives w.r.t. x1, x2, x3 (n, 3, t, q)."""
    values, derivatives = zip(*(element.shape_function(i, X, sizes)
                                for i in range(element.n_shape_functions)))
    scale = np.ones((3, len(sizes)))
    scale[:element.dim] = sizes.T  # d/dx_j = d/dxi_j / size_j
    return np.array(values), np.array(derivatives) / scale[None, :, :, None]


def field(element, nodal, X, sizes):
    """r = sum_i s_i e_i (3, t, q) and dr/dx (3, 3, t, q) for nodal vectors (t, n, 3)."""
    values, derivatives = evaluate(element, X, sizes)
    return (np.einsum("itq,tia->atq", values, nodal),
            np.einsum("ijtq,tia->ajtq", derivatives, nodal))


@pytest.mark.parametrize("code", ELEMENTS)
def test_each_dof_interpolates_its_nodal_value(code):
    # At node m the value and the gradient along x1, x2, x3 (the DOFs [r, r_x1, r_x2, r_x3])
    # of function i are delta(4 m + j, i): the nodal functionals give the identity matrix.
    element, rng = ELEMENTS[code], np.random.default_rng(1)
    sizes = random_sizes(rng, element)
    values, derivatives = evaluate(element, corner_points(element), sizes)
    functionals = np.concatenate([values[:, None], derivatives], axis=1)  # (n, 4, t, m)
    nodal = np.transpose(functionals, (3, 1, 0, 2)).reshape(-1, element.n_shape_functions,
                                                             len(sizes))  # (4 m + j, i, t)
    identity = np.eye(element.n_shape_functions)[..., None]
    assert np.abs(nodal - identity).max() < 1e-14


@pytest.mark.parametrize("code", ELEMENTS)
def test_derivatives_are_central_differences(code):
    # Along one coordinate every function is a polynomial of degree <= 3: the central
    # difference's error is delta^2 |f'''| / 6 <= 1e-10 * 18 / 6 = 3e-10 (|H'''| = 12, and
    # |G'''| = 6 times a size <= 3), its round-off about eps |f| / delta = 3e-11 (|f| <= 1.5);
    # 1e-8 leaves a margin of 30 over their sum.
    element, rng, delta = ELEMENTS[code], np.random.default_rng(2), 1e-5
    sizes = random_sizes(rng, element)
    X = random_points(rng, element)
    for i in range(element.n_shape_functions):
        dvalue = element.shape_function(i, X, sizes)[1]
        for j in range(3):
            step = np.zeros((3, 1))
            step[j] = delta
            difference = (element.shape_function(i, X + step, sizes)[0]
                          - element.shape_function(i, X - step, sizes)[0]) / (2 * delta)
            assert np.abs(difference - dvalue[j]).max() < 1e-8, (i, j)


@pytest.mark.parametrize("code", ELEMENTS)
def test_size_powers_scale_the_unit_functions(code):
    # s_i(sizes) = prod_k size_k^p_ik s_i(1), the factorization the compiled kernels use;
    # the plate reads the first two of three extents (the kernels' padded (t, 3)).
    element, rng = ELEMENTS[code], np.random.default_rng(3)
    sizes = random_sizes(rng, element)
    padded = np.hstack([sizes, rng.uniform(1, 2, (len(sizes), 3 - sizes.shape[1]))])
    X = random_points(rng, element)
    powers = np.asarray(element.size_powers)
    assert powers.shape == (element.n_shape_functions, 3) and powers.dtype.kind == "i"
    unit = np.ones((1, 3))
    for i in range(element.n_shape_functions):
        value, dvalue = element.shape_function(i, X, padded)
        unit_value, unit_dvalue = element.shape_function(i, X, unit)
        scale = np.prod(padded ** powers[i], axis=1)[:, None]
        np.testing.assert_allclose(value, scale * unit_value, rtol=1e-14, atol=1e-16)
        np.testing.assert_allclose(dvalue, scale * unit_dvalue, rtol=1e-14, atol=1e-16)
        np.testing.assert_array_equal(value, element.shape_function(i, X, sizes)[0])


def polynomial_field(rng, element, degree):
    """A random vector field f(x) (exponents, coefficients (3, m)) that the element reproduces.

    Degree 1: affine. Degree 3: the brick's all monomials of degree <= 3; the plate's
    p(x1, x2) of degree <= 3 plus x3 times a bilinear q(x1, x2).
    """
    k = element.dim

    def in_span(e):
        if degree == 1 or k == 3:
            return sum(e) <= degree
        return (e[2] == 0 and sum(e) <= 3) or (e[2] == 1 and max(e[:2]) <= 1)

    exponents = [e for e in itertools.product(range(4), repeat=3) if in_span(e)]
    return np.array(exponents), rng.normal(size=(3, len(exponents)))


def evaluate_polynomial(exponents, coefficients, x):
    """f (3, ...) and df/dx (3, 3, ...) at physical points x (3, ...)."""
    monomials = np.prod([x[j][None] ** exponents[:, j, None, None] for j in range(3)], axis=0)
    gradient = []
    for j in range(3):
        lowered = exponents.copy()
        lowered[:, j] = np.maximum(lowered[:, j] - 1, 0)
        factor = exponents[:, j, None, None] * np.prod(
            [x[m][None] ** lowered[:, m, None, None] for m in range(3)], axis=0)
        gradient.append(np.tensordot(coefficients, factor, axes=1))
    return np.tensordot(coefficients, monomials, axes=1), np.stack(gradient, axis=1)


@pytest.mark.parametrize("case", ["identity", "affine", "cubic"])
@pytest.mark.parametrize("code", ELEMENTS)
def test_reproduces_polynomial_fields(code, case):
    # e0 of the identity parameterization (r = x, r_x1 = e1, ...) gives r = x; that of an
    # affine map A x + c gives A x + c, and that of a field in the element's span (cubic in
    # the plane, bilinear r_x3 for the plate) that field, with its gradient, exactly.
    element, rng = ELEMENTS[code], np.random.default_rng(4)
    sizes = random_sizes(rng, element)
    origin = rng.normal(size=(len(sizes), 3))
    origin[:, element.dim:] = 0.0  # the plate's mid-surface is x3 = 0
    exponents, coefficients = polynomial_field(rng, element, 3 if case == "cubic" else 1)
    if case == "identity":
        coefficients = np.array([[1.0 * (e[a] == 1 and sum(e) == 1) for e in exponents]
                                 for a in range(3)])
    value, gradient = evaluate_polynomial(exponents, coefficients,
                                          physical(origin, sizes, corner_points(element)))
    nodal = np.concatenate([value[None], np.moveaxis(gradient, 1, 0)])  # (4, 3, t, m)
    nodal = np.transpose(nodal, (2, 3, 0, 1)).reshape(len(sizes), -1, 3)
    X = random_points(rng, element)
    expected, expected_gradient = evaluate_polynomial(exponents, coefficients,
                                                      physical(origin, sizes, X))
    position, dposition = field(element, nodal, X, sizes)
    assert np.abs(position - expected).max() < 1e-13 * np.abs(expected).max()
    assert np.abs(dposition - expected_gradient).max() < 1e-13 * np.abs(expected_gradient).max()


def test_node_orders_of_scikit_fem_and_chrono():
    # The plate's nodes are RefQuad's and MeshQuad()'s (and Chrono's A, B, C, D); the brick's
    # are MeshHex()'s, and its docstring's table: node k is Chrono's A E D B H F C G.
    quad, hexa = MeshQuad(), MeshHex()
    np.testing.assert_array_equal(np.array(PLATE.nodes).T, RefQuad.p)
    np.testing.assert_array_equal(np.array(PLATE.nodes).T, quad.p[:, quad.t[:, 0]])
    assert PLATE.nodes == CHRONO["3443"][1]
    np.testing.assert_array_equal(np.array(BRICK.nodes).T, hexa.p[:, hexa.t[:, 0]])
    assert "".join("ABCDEFGH"[CHRONO["3843"][1].index(n)] for n in BRICK.nodes) == "AEDBHFCG"
    for element in ELEMENTS.values():
        np.testing.assert_array_equal(element.doflocs, np.repeat(element.nodes, 4, axis=0))
    # Chrono's order is no scikit-fem hex: with it, MeshHex's facets leave the cube's faces.
    chrono = MeshHex(hexa.p, np.array([[tuple(v) for v in hexa.p.T].index(n)
                                       for n in CHRONO["3843"][1]])[:, None])
    planar = [np.ptp(chrono.p[:, facet], axis=1).min() == 0 for facet in chrono.facets.T]
    assert not all(planar)
    # init_tensor lists the vertices otherwise (the elements' docstrings): reorder its columns.
    quad = MeshQuad.init_tensor([0.0, 1.0], [0.0, 1.0])
    assert [tuple(c) for c in quad.p[:, quad.t[:, 0]].T] == [(0, 0), (0, 1), (1, 1), (1, 0)]
    hexa = MeshHex.init_tensor([0.0, 1.0], [0.0, 1.0], [0.0, 1.0])
    cycled = [(n[1], n[2], n[0]) for n in BRICK.nodes]
    assert [tuple(c) for c in hexa.p[:, hexa.t[:, 0]].T] == cycled


def compact_mass(element, sizes, thickness, rho=7850.0):
    """Mc_ij = int rho s_i s_j dV by 4 Gauss points per local coordinate xi (s_i s_j has degree
    <= 6 in each: exact to degree 7) and 2 across the plate's thickness (degree 2: exact to 3)."""
    x, w = np.polynomial.legendre.leggauss(4)
    rules = [(0.5 * (x + 1), 0.5 * w)] * element.dim
    if element.dim == 2:
        z, v = np.polynomial.legendre.leggauss(2)
        rules.append((0.5 * thickness * z, 0.5 * thickness * v))
    X = np.array(np.meshgrid(*[r[0] for r in rules], indexing="ij")).reshape(3, -1)
    W = np.prod(np.meshgrid(*[r[1] for r in rules], indexing="ij"), axis=0).ravel()
    S = evaluate(element, X, sizes)[0][:, 0]
    return rho * np.prod(sizes) * (S * W) @ S.T


@pytest.mark.parametrize("code", ELEMENTS)
def test_mass_matrix_matches_chrono(code):
    # The fixture's element: plate 1 x 1, h = 0.01; cube 1 x 1 x 1; rho = 7850. Its nodes are
    # in Chrono's order: permute them to the element's (the same for the plate).
    element = ELEMENTS[code]
    prefix, corners = CHRONO[code]
    reference = np.loadtxt(DATA / f"{prefix}_MassMatrix.txt")
    order = [4 * corners.index(n) + j for n in element.nodes for j in range(4)]
    reference = reference[np.ix_(order, order)]
    M = compact_mass(element, np.ones((1, element.dim)), THICKNESS)
    assert np.abs(M - reference).max() < 1e-12 * np.abs(reference).max()
    nonzero = reference != 0
    assert np.abs(M[nonzero] / reference[nonzero] - 1).max() < 1e-12
    if code == "3843":
        assert M[0, 0] == pytest.approx(394.78439153, rel=1e-10)


def neighbours(rng, element, direction):
    """Two elements sharing the face (edge) normal to ``direction``, random nodal vectors.

    Element 0 spans [0, size0] along ``direction``, element 1 [size0, size0 + size1]; the
    in-face extents are shared. Returns the nodal vectors (2, n, 3) and the sizes (2, k).
    """
    k = element.dim
    sizes = np.tile(rng.uniform(0.5, 2.0, k), (2, 1))
    sizes[:, direction] = rng.uniform(0.5, 2.0, 2)
    step = np.eye(k, dtype=int)[direction]
    vectors = {}  # global node (corner of the two-element grid) -> its 4 nodal vectors
    nodal = np.array([[vectors.setdefault(tuple(np.add(n, e * step)), rng.normal(size=(4, 3)))
                       for n in element.nodes] for e in range(2)])
    return nodal.reshape(2, -1, 3), sizes


def across(rng, element, direction, n_points=40):
    """Position and gradient (dr/dx1, dr/dx2, dr/dx3) on the shared face from both sides."""
    nodal, sizes = neighbours(rng, element, direction)
    X = random_points(rng, element, n_points)
    sides = []
    for e, xi in ((0, 1.0), (1, 0.0)):
        X[direction] = xi
        sides.append(field(element, nodal[e:e + 1], X, sizes[e:e + 1]))
    return sides


@pytest.mark.parametrize("direction", [0, 1, 2])
def test_brick_is_conforming_across_a_face(direction):
    # Position and in-face gradients are continuous (to round-off: measured exactly equal);
    # the normal gradient is not: measured jumps 0.75, 0.34, 0.47 of the largest gradient
    # entry across the faces normal to x1, x2, x3.
    rng = np.random.default_rng(5 + direction)
    (r0, g0), (r1, g1) = across(rng, BRICK, direction)
    in_face = [j for j in range(3) if j != direction]
    assert np.abs(r0 - r1).max() < 1e-13 * np.abs(r0).max()
    assert np.abs(g0[:, in_face] - g1[:, in_face]).max() < 1e-13 * np.abs(g0).max()
    assert np.abs(g0[:, direction] - g1[:, direction]).max() > 0.1 * np.abs(g0).max()


@pytest.mark.parametrize("direction", [0, 1])
def test_plate_edge_continuity_and_slope_jump(direction):
    # Across a shared edge: position (at every x3, so r_x3 too) and the gradient along the
    # edge are continuous, the slope across it jumps (the Adini plate is non-conforming):
    # for standard normal nodal vectors the largest jump on the edge is of the order of the
    # slope itself, measured 0.40 and 0.41 of its largest entry (edges normal to x1, x2).
    rng = np.random.default_rng(8 + direction)
    (r0, g0), (r1, g1) = across(rng, PLATE, direction)
    along = 1 - direction
    assert np.abs(r0 - r1).max() < 1e-13 * np.abs(r0).max()
    assert np.abs(g0[:, [along, 2]] - g1[:, [along, 2]]).max() < 1e-13 * np.abs(g0).max()
    jump = np.abs(g0[:, direction] - g1[:, direction]).max() / np.abs(g0[:, direction]).max()
    assert jump > 0.1


def test_errors_name_the_argument():
    X = np.full((3, 2), 0.5)
    with pytest.raises(IndexError, match=r"^i: expected .* \[0, 16\) of the plate 3443, got 16"):
        PLATE.shape_function(16, X, np.ones((1, 2)))
    with pytest.raises(ValueError, match=r"^sizes: expected .* \(n_elements, 2 or 3\) of the "
                                         r"plate 3443, got shape \(2,\)"):
        PLATE.shape_function(0, X, np.ones(2))
    with pytest.raises(ValueError, match=r"^sizes: expected .* \(n_elements, 3\) of the brick "
                                         r"3843, got shape \(1, 2\)"):
        BRICK.shape_function(0, X, np.ones((1, 2)))
    with pytest.raises(ValueError, match=r"^X: expected local points of shape \(3, n_points\)"):
        BRICK.shape_function(0, np.ones((2, 4)), np.ones((1, 3)))
    # the plate's points of two rows lie on the mid-surface
    np.testing.assert_array_equal(PLATE.shape_function(3, X[:2], np.ones((1, 2)))[0], 0.0)
