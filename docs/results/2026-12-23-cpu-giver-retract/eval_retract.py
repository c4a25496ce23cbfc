"""``python eval_retract.py DELAY SPEED DISTANCE RUN_DIR [handover.evaluate overrides]``: the evaluation app with
the withdrawing giver of ``retract.py`` (pass ``sim.use_graph=false``)."""

import sys
from pathlib import Path

from retract import patch_giver_retraction

from handover.evaluate import run_evaluation
from handover.sim.config import compose_config

patch_giver_retraction(*map(float, sys.argv[1:4]))
run_evaluation(compose_config(sys.argv[5:], "evaluate"), Path(sys.argv[4]))
