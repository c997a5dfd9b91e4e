"""One 40 000-iteration fit of a model on the two-link data, for an
instruction count that no other load on the machine moves: run it under
callgrind and sum the core's functions::

    RAYON_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file=cg.out \\
        python benches/fit_calls.py gng-dataset
    callgrind_annotate --inclusive=no cg.out | grep stragen_core \\
        | awk '{gsub(",", "", $1); s += $1} END {print s}'

The fits, history off unless ``--history`` (the default history):

* ``gng-dataset``: ``GNG(features=["effector"])`` on ``two_link(seed=0)``,
  the default call of the speed issue's item 3;
* ``gng-array``: ``GNG()`` on its 2-column effector array, minigng's input
  in ``benches/bench_gng_peers.py``;
* ``gwr``, ``gcs``: ``GWR`` and ``GCS`` on the effector of the dataset;
* ``stragen``: ``Stragen(seed=0)`` on the dataset.

``RAYON_NUM_THREADS=1`` keeps a run on one thread, so that callgrind's
count of the core is the whole of it. A benchmark, not a test: nothing is
asserted.
"""

import sys

import numpy as np

from stragen import GCS, GNG, GWR, Stragen, datasets

SIGNALS = 40_000


def main() -> None:
    names = ("gng-dataset", "gng-array", "gwr", "gcs", "stragen")
    which = next((a for a in sys.argv[1:] if not a.startswith("--")), "gng-dataset")
    if which not in names:
        sys.exit(f"fit_calls.py: unknown fit {which!r}; one of {', '.join(names)}")
    every = {} if "--history" in sys.argv else {"history_every": 0}
    ds = datasets.two_link(seed=0)
    if which == "gng-dataset":
        GNG(features=["effector"], **every).fit(ds, SIGNALS)
    elif which == "gng-array":
        GNG(**every).fit(np.ascontiguousarray(ds.data[:, 2:4]), SIGNALS)
    elif which == "gwr":
        GWR(features=["effector"], **every).fit(ds, SIGNALS)
    elif which == "gcs":
        GCS(features=["effector"], **every).fit(ds, SIGNALS)
    else:
        Stragen(seed=0, **every).fit(ds, SIGNALS)


if __name__ == "__main__":
    main()
