"""Studies: the computations behind committed results, each a module with ``run(...) -> data``.

A study may read input files (through :mod:`layout_opt.config`) and return JSON-able data or frozen
records; it imports no matplotlib and writes nothing. The CLI (or ``python -m``) writes the files and
:mod:`layout_opt.plots` draws the figures. The core (``model``, ``geometry``, ``problem``, ``optimize``)
never imports a study.

* :mod:`.optimal_set`: the optimal set of the paper's problem (``results/optimal-set/facts.json``);
* :mod:`.paper_figures`: the data of the seed paper's Fig. 2-6 and the first-order validity plot
  (``results/paper/``, via ``layout-opt paper``);
* :mod:`.pareto_front`: the front.json / front.csv data and summary of a traced Pareto front
  (``results/pareto/<name>/``, via ``layout-opt pareto``);
* :mod:`.verify_tables`: the stationarity table and the relaxation report (``results/verify/``);
* :mod:`.crb`: the Cramer-Rao design study (``results/crb/``, via ``layout-opt crb-study``).

Submodules are imported on use (``import layout_opt.studies`` loads none of them).
"""
