"""The four-object imitation with the 17 values at seeds 0, 1 and 2, each without and with
``curriculum=failure_weighted`` in its DAgger rollouts, on each object's 1,024 held-out episodes (CPU,
deterministic; the thirty-first session's ``compare.py`` tables): each seed's pair episode by episode, on the hard
starts and the others, and by ending.

``cd docs/results/2026-12-25d-cpu-failure-weighted-imitation && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parent
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_study  # noqa: E402

IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
SEED2 = RESULTS / "2026-12-25b-cpu-imitation-seed2"
UNIFORM = {0: IMITATION / "ev_imit_sym_{}", 1: RESULTS / "2026-12-24n-cpu-grip-observed" / "ev_imit_sym_s1_{}",
           2: SEED2 / "ev_imit_sym_s2_{}"}  # fmt: skip
WEIGHTED = {0: HERE / "ev_imit_sym_s0_fw_{}", 1: HERE / "ev_imit_sym_s1_fw_{}", 2: SEED2 / "ev_imit_sym_s2_fw_{}"}
PATTERNS = {
    **{f"seed {s}": p for s, p in UNIFORM.items()},
    **{f"seed {s}, failure_weighted": p for s, p in WEIGHTED.items()},
}
PAIRS = [(f"seed {s}", f"seed {s}, failure_weighted") for s in UNIFORM]
print_study(PATTERNS, PAIRS, starts=IMITATION / "ev_imit_fixed_{}")  # the recorded starts
