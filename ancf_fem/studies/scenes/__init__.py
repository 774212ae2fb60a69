"""The models the studies run, one module per scene, each citing its benchmark (docs/benchmarks.rst).

* :mod:`~ancf_fem.studies.scenes.pendulum`: the flexible pendulum of Berzeri
  and Shabana (sec. 5), 3243 beam or planar 2222 cable, its integrators,
  runs, tip and energy errors and reference;
* :mod:`~ancf_fem.studies.scenes.spin_up`: the spin-up beam of Simo and
  Vu-Quoc (sec. 5) on a hub with a prescribed rotation;
* :mod:`~ancf_fem.studies.scenes.roll_up`: the cantilever rolled up by an end
  moment (sec. 2), every element against the exact arc;
* :mod:`~ancf_fem.studies.scenes.cantilever`: the k = 3 cantilever under a
  dead tip force against the extensible elastica, every element (and
  Exudyn's cable), and the time to reach an error;
* :mod:`~ancf_fem.studies.scenes.exudyn_peer`: the optional peer code
  Exudyn (the extra ``peers``): loading it, its static cantilever.

The demos (``demos/``) and benchmarks (``benchmarks/``) of the source tree
import their models from here and add their tables, plots and command lines.
"""
