"""The thin plate 3433 (gradient-deficient, Adini-Dufva-Shabana): nodal interpolation, first
and second derivatives in parameter space, the span, conformity across shared edges, the
scikit-fem DOF layout and assembly, and the errors for elements that are no ordered rectangle."""

import itertools

import numpy as np
import pytest
from skfem import Basis, BilinearForm, CellBasis, ElementVector, MeshQuad, asm
from skfem.refdom import RefQuad

from ancf_fem.elements import ElementPlateANCF3433, ElementPlateANCF3443
from ancf_fem.elements.incomplete_cubic import incomplete_cubic, incomplete_cubic_hessian
from ancf_fem.mapping import ordered_mesh

PLATE = ElementPlateANCF3433()
#: The span: xi1^p xi2^q with p, q <= 3 and min(p, q) <= 1 (12 monomials).
SPAN = [(p, q) for p, q in itertools.product(range(4), repeat=2) if min(p, q) <= 1]


def grid():
    """2 x 2 elements of unequal extents a = 0.7, 1.3 and b = 0.5, 0.8, off the origin."""
    return ordered_mesh(MeshQuad.init_tensor([0.5, 1.2, 2.5], [-0.4, 0.1, 0.9]), PLATE)


def vector_basis(mesh, **kwargs):
    return Basis(mesh, ElementVector(PLATE, dim=3), **kwargs)


def all_functions(X, sizes):
    """Values (12, t, q), gradients (12, 2, t, q), Hessians (12, 2, 2, t, q) in x1, x2."""
    return [np.array(f) for f in zip(*(PLATE.parameter_basis(i, X, sizes) for i in range(12)))]


def test_span_has_twelve_monomials():
    assert len(SPAN) == 12 == PLATE.n_shape_functions


def test_each_dof_interpolates_its_nodal_value():
    # Through scikit-fem's mapping (sizes from DF) at the RefQuad vertices of every element of
    # the 2 x 2 grid: at node m the value, d/dx1, d/dx2 of function i are delta(3 m + j, i).
    mesh = grid()
    basis = CellBasis(mesh, PLATE, quadrature=(RefQuad.p.astype(float), np.full(4, 0.25)))
    fields = [basis.basis[i][0] for i in range(12)]
    functionals = np.array([[np.asarray(f), f.grad[0], f.grad[1]] for f in fields])  # (i, j, t, m)
    nodal = np.transpose(functionals, (3, 1, 0, 2)).reshape(12, 12, mesh.t.shape[1])
    assert np.abs(nodal - np.eye(12)[..., None]).max() < 1e-14
    # the sizes read from DF: a, b of each element
    sizes = PLATE.element_sizes(basis.mapping)
    np.testing.assert_allclose(sizes, np.ptp(mesh.p[:, mesh.t], axis=1).T, rtol=1e-15)


def test_functions_are_the_3443s_mid_surface_functions():
    # s_r, a s_x1, b s_x2 of each node are the 3443's first three functions of that node at
    # x3 = 0, values and derivatives (its derivatives are local: d/dxi = size d/dx).
    rng = np.random.default_rng(1)
    sizes, X = rng.uniform(0.3, 3.0, (3, 2)), rng.uniform(0.0, 1.0, (2, 40))
    values, gradients, _ = all_functions(X, sizes)
    full = ElementPlateANCF3443()
    for i in range(12):
        node, kind = divmod(i, 3)
        value, dvalue = full.shape_function(4 * node + kind, X, sizes)
        np.testing.assert_array_equal(values[i], value)
        np.testing.assert_allclose(gradients[i], dvalue[:2] / sizes.T[:, :, None],
                                   rtol=1e-14, atol=1e-15)


def test_incomplete_cubic_hessian_keeps_the_first_derivative_path():
    # The Hessian helper returns the values and gradients of incomplete_cubic, bit for bit.
    xi = np.random.default_rng(2).uniform(0.0, 1.0, (2, 30))
    for corner, direction in itertools.product(PLATE.nodes, (None, 0, 1)):
        value, gradient, hessian = incomplete_cubic_hessian(xi, corner, direction)
        first = incomplete_cubic(xi, corner, direction)
        assert len(first) == 2 and hessian.shape == (2, 2, 30)
        np.testing.assert_array_equal(value, first[0])
        np.testing.assert_array_equal(gradient, first[1])
        np.testing.assert_array_equal(hessian, np.swapaxes(hessian, 0, 1))


def test_derivatives_are_central_differences():
    # A step delta in x_j is delta / size_j in xi_j. Each function is a product of cubics in
    # xi1 and xi2: the central difference's error is delta^2 |f'''| / 6 with f''' a third
    # x_j-derivative of the value or of the gradient, at most 12 / s^4 for s = min(1,
    # smallest extent) (|H'''| = 12, |L'| = 1, |G'''| = 6 times an extent); the round-off
    # eps |f| / delta (|f| <= 15) is below 1e-9. Measured: 1.2e-9 (gradients) and 1.4e-9
    # (Hessians) against the bound 3.5e-9 (smallest extent 0.53).
    rng, delta = np.random.default_rng(3), 1e-5
    sizes, X = rng.uniform(0.3, 3.0, (3, 2)), rng.uniform(0.1, 0.9, (2, 50))
    values, gradients, hessians = all_functions(X, sizes)
    bound = delta**2 / 6 * 12 / min(1.0, sizes.min()) ** 4 + 1e-9
    for j in range(2):
        step = np.zeros((2, len(sizes), 1))
        step[j] = delta / sizes[:, j, None]
        plus, minus = all_functions(X[:, None] + step, sizes), all_functions(X[:, None] - step,
                                                                              sizes)
        dvalue = (plus[0] - minus[0]) / (2 * delta)
        dgradient = (plus[1] - minus[1]) / (2 * delta)
        assert np.abs(dvalue - gradients[:, j]).max() < bound
        assert np.abs(dgradient - hessians[:, :, j]).max() < bound
    np.testing.assert_array_equal(hessians, np.swapaxes(hessians, 1, 2))


def monomial(p, q, x):
    """x1^p x2^q, its gradient (2, ...) and its Hessian (2, 2, ...) at x (2, ...)."""
    def power(t, n, k):  # d^k/dt^k t^n
        return np.prod(np.arange(n, n - k, -1)) * t ** max(n - k, 0) if n >= k else 0 * t

    def d(k1, k2):
        return power(x[0], p, k1) * power(x[1], q, k2)

    return (d(0, 0), np.array([d(1, 0), d(0, 1)]),
            np.array([[d(2, 0), d(1, 1)], [d(1, 1), d(0, 2)]]))


def nodal_coordinates(basis, components):
    """e of a vector field: components (3 callables x -> (f, grad, hess)) at the mesh vertices."""
    e = np.zeros(basis.N)
    for a, f in enumerate(components):
        value, gradient, _ = f(basis.mesh.p)
        for j, nodal in enumerate([value, gradient[0], gradient[1]]):
            e[basis.nodal_dofs[3 * j + a]] = nodal
    return e


def test_reproduces_every_monomial_of_the_span():
    # Nodal data of x1^p x2^q (r, r_x1, r_x2 at the vertices) on the 2 x 2 grid of unequal
    # extents off the origin: the interpolated field and its grad and hess are the monomial's
    # at the quadrature points, to round-off. Field k carries monomials k, k + 1, k + 2 of the
    # span in its three components. Measured: largest error 7.6e-16 (values), 6.1e-16
    # (grad), 1.3e-15 (hess), relative to the largest entry of each (or 1).
    basis = vector_basis(grid())
    x = np.asarray(basis.global_coordinates())  # (2, t, q)
    worst = np.zeros(3)
    for k in range(len(SPAN)):
        exponents = [SPAN[(k + a) % len(SPAN)] for a in range(3)]
        components = [lambda y, p=p, q=q: monomial(p, q, y) for p, q in exponents]
        field = basis.interpolate(nodal_coordinates(basis, components))
        assert field.grad.shape == (3, 2) + x.shape[1:]
        assert field.hess.shape == (3, 2, 2) + x.shape[1:]
        expected = [np.array(e) for e in zip(*(f(x) for f in components))]
        for n, (got, want) in enumerate(zip((np.asarray(field), field.grad, field.hess), expected)):
            worst[n] = max(worst[n], np.abs(got - want).max() / max(np.abs(want).max(), 1.0))
    assert worst.max() < 1e-14, worst


def test_probes_evaluate_the_field_at_points():
    # scikit-fem's probes pass points of ElementVector.dim = 3 rows: the element reads the first
    # two. At points inside, on an edge and at corners of the grid the probed field is the cubic
    # field's (measured error 4.4e-16).
    basis = vector_basis(grid())
    exponents = [(3, 1), (1, 3), (2, 1)]
    components = [lambda y, p=p, q=q: monomial(p, q, y) for p, q in exponents]
    x = np.array([[0.9, 2.0, 0.5, 2.5, 1.2], [0.0, 0.5, -0.4, 0.9, 0.3]])
    probed = (basis.probes(x) @ nodal_coordinates(basis, components)).reshape(3, -1)
    expected = np.array([f(x)[0] for f in components])
    assert np.abs(probed - expected).max() < 1e-14 * np.abs(expected).max()


def test_position_functions_sum_to_one():
    # sum_k s_r^k = 1 (the constant field), and so their derivatives sum to zero. Measured:
    # 3.3e-16, 2.2e-16 (gradients), 1.8e-15 (Hessians).
    rng = np.random.default_rng(4)
    sizes, X = rng.uniform(0.3, 3.0, (3, 2)), rng.uniform(0.0, 1.0, (2, 50))
    values, gradients, hessians = all_functions(X, sizes)
    assert np.abs(values[::3].sum(axis=0) - 1).max() < 1e-14
    assert np.abs(gradients[::3].sum(axis=0)).max() < 1e-13
    assert np.abs(hessians[::3].sum(axis=0)).max() < 1e-13


def neighbour_pairs(mesh, direction):
    """(element, neighbour) pairs of the grid sharing an edge normal to x_{direction + 1}."""
    centres = mesh.p[:, mesh.t].mean(axis=1)
    n = mesh.t.shape[1]
    return [(i, j) for i, j in itertools.product(range(n), repeat=2)
            if centres[1 - direction, i] == centres[1 - direction, j]
            and 0 < centres[direction, j] - centres[direction, i] < np.ptp(mesh.p[direction]) / 2
            + 1e-12]


@pytest.mark.parametrize("direction", [0, 1])
def test_edge_continuity_and_slope_jump(direction):
    # Random standard normal nodal vectors on the 2 x 2 grid, at 20 points along each of the
    # two interior edges normal to x1 (direction 0) or x2 (1), from both sides: the position
    # and the gradient along the edge agree to round-off (measured 0 and 0 across the edges
    # normal to x1, 1.2e-16 and 1.7e-16 of their largest entries across those normal to x2),
    # the slope across the edge jumps (the Adini non-conformity): largest jump measured 0.39
    # (edges normal to x1) and 0.84 (normal to x2) of the largest entry of that slope, and
    # exactly 0 at the nodes (the shared nodal r_x1, r_x2).
    mesh = grid()
    rng = np.random.default_rng(10 + direction)
    e = rng.normal(size=vector_basis(mesh).N)
    t = np.concatenate([[0.0, 1.0], rng.uniform(0.0, 1.0, 18)])

    def basis_of(mesh, elements, X):
        return CellBasis(mesh, ElementVector(PLATE, dim=3), quadrature=(X, np.ones(len(t))),
                         elements=np.asarray(elements))

    pairs = np.array(neighbour_pairs(mesh, direction))
    assert pairs.shape == (2, 2)
    sides = []
    for elements, xi in ((pairs[:, 0], 1.0), (pairs[:, 1], 0.0)):
        X = np.zeros((2, len(t)))
        X[direction], X[1 - direction] = xi, t
        sides.append(basis_of(mesh, elements, X).interpolate(e))
    first, second = sides
    along = 1 - direction
    scale = np.abs(first.grad).max()
    assert np.abs(first - second).max() < 1e-14 * np.abs(first).max()
    assert np.abs(first.grad[:, along] - second.grad[:, along]).max() < 1e-14 * scale
    jump = np.abs(first.grad[:, direction] - second.grad[:, direction])
    assert jump[..., :2].max() < 1e-14 * scale  # at the nodes
    assert jump.max() > 0.2 * np.abs(first.grad[:, direction]).max()


def test_dof_layout_has_36_coordinates():
    element = ElementVector(PLATE, dim=3)
    one = Basis(ordered_mesh(MeshQuad(), PLATE), element)
    assert one.N == 36 == element.nodal_dofs * 4 and one.element_dofs.shape == (36, 1)
    assert element.dofnames[:6] == ["u^1", "u^2", "u^3", "u_x1^1", "u_x1^2", "u_x1^3"]
    np.testing.assert_array_equal(PLATE.doflocs, np.repeat(RefQuad.p.T, 3, axis=0))
    assert PLATE.dim == 2 and PLATE.maxdeg == 3 and PLATE.refdom is RefQuad
    assert vector_basis(grid()).N == 9 * 9  # 9 vertices of 3 vectors of 3 components


def test_assembles_mass_and_bending_forms():
    # On the 2 x 2 grid (default quadrature, 4 x 4 Gauss points: exact for both forms):
    # e^T M e = area for the constant unit field, and the bending form int r_xixj . v_xixj
    # is symmetric and vanishes exactly on the affine fields (3 components x {1, x1, x2}):
    # its null space has dimension 9 (the slopes shared at the nodes join the elements).
    # Measured: area to 2.2e-16, asymmetry of K 1.5e-17, K e_affine 3.6e-16, the 9 null
    # eigenvalues below 8.1e-17 and the 10th 1.9e-3, all relative to the largest.
    mesh = grid()
    basis = vector_basis(mesh)

    @BilinearForm
    def mass(u, v, w):
        return np.einsum("i...,i...->...", u, v)

    @BilinearForm
    def bending(u, v, w):
        return np.einsum("ijk...,ijk...->...", u.hess, v.hess)

    M, K = asm(mass, basis).toarray(), asm(bending, basis).toarray()
    def zero(y):
        return tuple(0 * f for f in monomial(0, 0, y))

    unit = nodal_coordinates(basis, [lambda y: monomial(0, 0, y), zero, zero])
    area = np.prod(np.ptp(mesh.p, axis=1))
    assert unit @ M @ unit == pytest.approx(area, rel=1e-13)
    assert np.abs(K - K.T).max() < 1e-13 * np.abs(K).max()
    for p, q in [(0, 0), (1, 0), (0, 1)]:
        affine = nodal_coordinates(basis, [lambda y: monomial(p, q, y)] * 3)
        assert np.abs(K @ affine).max() < 1e-12 * np.abs(K).max()
    eigenvalues = np.linalg.eigvalsh(K)
    assert np.sum(eigenvalues < 1e-10 * eigenvalues.max()) == 9


def test_errors_for_elements_that_are_no_ordered_rectangle():
    # scikit-fem's init_tensor lists the vertices A, D, C, B: dx/dxi is anti-diagonal.
    with pytest.raises(ValueError, match=r"^mesh: element 0 is not an axis-aligned rectangle "
                                         r"with its vertices in the order A \(0, 0\), B \(1, 0\)"
                                         r".*ordered_mesh"):
        vector_basis(MeshQuad.init_tensor([0.0, 1.0], [0.0, 1.0]))
    # reversed orientation C, D, A, B: dx/dxi = diag(-a, -b)
    square = ordered_mesh(MeshQuad(), PLATE)
    with pytest.raises(ValueError, match=r"^mesh: element 0 is not"):
        vector_basis(MeshQuad(square.p, np.roll(square.t, 2, axis=0)))
    # a trapezoid: move the vertex of element 1 only (vertex 2 of a 2 x 1 strip)
    strip = ordered_mesh(MeshQuad.init_tensor([0.0, 1.0, 2.0], [0.0, 1.0]), PLATE)
    alone = [v for v in strip.t[:, 1] if v not in strip.t[:, 0]][0]
    p = strip.p.copy()
    p[0, alone] += 0.1
    trapezoid = MeshQuad(p, strip.t)
    with pytest.raises(ValueError, match=r"^mesh: element 1 is not .* its vertices are "):
        vector_basis(trapezoid)
    # on a subset of elements the message names the mesh's element
    with pytest.raises(ValueError, match=r"^mesh: element 1 is not"):
        CellBasis(trapezoid, PLATE, elements=np.array([1]))
    CellBasis(trapezoid, PLATE, elements=np.array([0]))  # element 0 is a rectangle
    with pytest.raises(IndexError, match=r"^i: expected .* \[0, 12\) of the plate 3433, got 12"):
        PLATE.parameter_basis(12, np.full((2, 1), 0.5), np.ones((1, 2)))
    with pytest.raises(ValueError, match=r"^sizes: expected .* \(n_elements, 2\)"):
        PLATE.parameter_basis(0, np.full((2, 1), 0.5), np.ones(2))
