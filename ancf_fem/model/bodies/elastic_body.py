"""What the static solver asks of every elastic body, ANCF or solid: its static problem.

(Each body keeps its own ``compiled_static_model`` beside its
``internal_force_and_tangent``: :mod:`ancf_fem.solvers.compiled_static` compiles a
body only when the class that defines the first also defines the second.)"""


class ElasticBody:
    """Base of the bodies with elastic coordinates (:class:`~ancf_fem.model.bodies.ancf_body.ANCFBody`,
    :class:`~ancf_fem.model.bodies.solid.SolidBody`); not used on its own."""

    def static_problem(self, e_start=None, free=None, f_ext=None, state_load=None, t=None):
        """The static problem that ``solve_static(body, free=..., f_ext=...)`` solves:
        :func:`~ancf_fem.model.system.static_problem.body_problem`."""
        from ..system.static_problem import body_problem  # on use: its results import the bodies
        return body_problem(self, e_start, free, f_ext, state_load, t)
