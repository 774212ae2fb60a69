"""What the static solver asks of every elastic body, ANCF or solid: its static problem and its
compiled static model."""


class ElasticBody:
    """Base of the bodies with elastic coordinates (:class:`~ancf_fem.model.bodies.ancf_body.ANCFBody`,
    :class:`~ancf_fem.model.bodies.solid.SolidBody`); not used on its own."""

    def static_problem(self, e_start=None, free=None, f_ext=None, state_load=None, t=None):
        """The static problem that ``solve_static(body, free=..., f_ext=...)`` solves:
        :func:`~ancf_fem.model.system.static_problem.body_problem`."""
        from ..system.static_problem import body_problem  # on use: its results import the bodies
        return body_problem(self, e_start, free, f_ext, state_load, t)

    def compiled_static_model(self, e, free):
        """(:class:`~ancf_fem.model.assembly.compiled_model.CompiledModel`, "") of
        :meth:`internal_force_and_tangent` on the ``free`` coordinates, the others held at ``e``,
        or (None, the reason it cannot be compiled): for the compiled static Newton
        (:mod:`ancf_fem.solvers.compiled_static`)."""
        from ..assembly.compiled_model import compiled_body  # on use: it imports the bodies
        return compiled_body(self, e, free)
