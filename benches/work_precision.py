"""Work-precision benchmark of issue 4 (section 1): a thin wrapper of ``stickslip bench``.

The code is in ``python/stickslip/bench.py`` (measuring, targets, tables, plots) and
``python/stickslip/bench_cli.py`` (the options); the peers' right-hand-side port and wrappers
are in ``benches/peers/``. Run from the repository root::

    python benches/work_precision.py [--quick] [--case fig5|fig11] [--peers scipy diffrax]

which is the same as ``stickslip bench ...``; see ``--help``.
"""

from __future__ import annotations

import sys

from stickslip.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
