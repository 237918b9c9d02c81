"""Studies: many learning runs from a TOML grid, on Dask, one Parquet row per run.

:mod:`~distorder.study.spec` parses the grid, :mod:`~distorder.study.runner` runs it in
batches on a Dask cluster, :mod:`~distorder.study.store` commits each batch atomically (so
a study killed at any moment resumes where it stopped) and :mod:`~distorder.study.report`
draws the results. The commands are ``distorder study SPEC --out DIR`` and
``distorder report DIR --out report.html``; the results load with
``pandas.read_parquet(DIR)``. Dask, pyarrow and pandas come with ``distorder[study]``;
this package imports them only in its runner, store and report.

Examples
--------
>>> spec = parse_spec('[grid]\\nstrategy = "walk"\\nlayout = ["uniform", "circle"]\\n'
...     'n = 20\\nseeds = 1')
>>> [(r.params["layout"], r.params["n"], r.params["seed"]) for r in spec.runs]
[('uniform', 20, 1), ('circle', 20, 1)]
"""

from .spec import Run, Spec, StudyError, load_spec, parse_spec

__all__ = ["Run", "Spec", "StudyError", "load_spec", "parse_spec"]
