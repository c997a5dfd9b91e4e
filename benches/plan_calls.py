"""A fixed number of ``net.plan`` calls, for an instruction count that no
other load on the machine moves: run it under callgrind with and without
the calls, and divide the difference by their number::

    valgrind --tool=callgrind python benches/plan_calls.py 2000
    valgrind --tool=callgrind python benches/plan_calls.py 0

The map and pairs are ``benches/bench_plan_python.py``'s (Dijkstra, the
thesis's two-link map); ``--batch`` plans the same pairs in one
``plan_batch`` call instead (with ``RAYON_NUM_THREADS=1``: the core's own
work and the batch's arrays, no per-call binding). A benchmark, not a
test: nothing is asserted.
"""

import sys

from bench_plan_python import thesis_map_and_pairs


def main():
    count = int(next((a for a in sys.argv[1:] if a.isdigit()), "2000"))
    net, starts, goals = thesis_map_and_pairs()
    starts, goals = starts[:count], goals[:count]
    # One of each first, so that both runs build the same planner state.
    net.plan(0, 1, method="dijkstra")
    net._model.plan_batch([0], [1], "dijkstra", None)
    if "--batch" in sys.argv:
        net._model.plan_batch(starts, goals, "dijkstra", None)
    else:
        for s, g in zip(starts, goals):
            net.plan(s, g, method="dijkstra")


if __name__ == "__main__":
    main()
