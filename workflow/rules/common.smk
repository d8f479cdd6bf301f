# The checked config, the case groups and the paths every other rule file uses.
#
# The config is checked here, while the Snakefile is parsed: a bad value stops the workflow before
# any job runs, with a message naming the key and the allowed values (sphstudy.campaign.check_config,
# the same check `sphstudy campaign` makes).

import os
import sys
from pathlib import Path

import sphstudy.analysis
from sphstudy.campaign import check_config, job_command
from sphstudy.cases.registry import VALIDATION_CASES
from sphstudy.cases.table import CASES
from sphstudy.config import KERNELS

try:
    CAMPAIGN = check_config(config)
except ValueError as error:
    raise WorkflowError(f"bad campaign config: {error}") from None

PRESET = CAMPAIGN["preset"]
RESULTS = CAMPAIGN["results"]
RUN = f"{RESULTS}/{PRESET}"  # everything of the Table 2 study at this preset
ACCURACY = f"{RESULTS}/accuracy"
SIMULATION = CAMPAIGN["resources"]
SELECTED = CAMPAIGN["cases"]

# The command that runs sphstudy reaches the jobs through the environment, not through params or
# the rule's code: snakemake reruns a job whose params or code change, and moving to another
# virtual environment must not rerun every simulation.  Jobs (local or on SLURM) inherit it.
os.environ["SPHSTUDY"] = config.get("sphstudy_command") or job_command()

# The case groups of the paper's comparisons, in Table 2 order.
GAS_ONLY = [name for name in SELECTED if CASES[name].liquid is None]
LIQUID = [name for name in SELECTED if CASES[name].liquid is not None]
FIG8_PANELS = {  # Fig. 8a: the parallel nozzle with L1; Fig. 8b: the angle nozzle with L2
    "PAR, L1": [n for n in LIQUID if CASES[n].nozzle == "PAR" and CASES[n].liquid == "L1"],
    "ANG, L2": [n for n in LIQUID if CASES[n].nozzle == "ANG" and CASES[n].liquid == "L2"],
}


wildcard_constraints:
    case="|".join(CASES),
    vcase="|".join(VALIDATION_CASES),
    kernel="|".join(KERNELS),
    n=r"\d+",


def summary_path(case):
    return f"{RUN}/{case}/summary.json"


TABLE3 = f"{RUN}/table3.csv"
CASES_TABLE = f"{RUN}/cases.csv"
FIG6 = f"{RUN}/fig6_profiles.png"
FIG6_DATA = f"{RUN}/fig6_profiles.csv"
FIG8 = f"{RUN}/fig8_frequency.png"
FIG8_DATA = f"{RUN}/fig8_frequency.csv"
ACCURACY_TABLE = f"{ACCURACY}/accuracy.csv"


def atomizer_outputs():
    """The Table 2 study's final files; a figure only where the campaign has a case for it."""
    outputs = [TABLE3, CASES_TABLE, f"{RUN}/campaign.json"]
    outputs += [summary_path(case) for case in SELECTED]
    if GAS_ONLY:
        outputs += [FIG6, FIG6_DATA]
    if any(FIG8_PANELS.values()):
        outputs += [FIG8, FIG8_DATA]
    return outputs


ACCURACY_CASES = sorted({name for name, _, _ in CAMPAIGN["accuracy"]})


def accuracy_run_path(name, kernel, n):
    return f"{ACCURACY}/runs/{name}/{kernel}_n{n}.json"


def accuracy_outputs():
    return [ACCURACY_TABLE] + [f"{ACCURACY}/{name}_pareto.png" for name in ACCURACY_CASES]


# The analysis code is an input of every per-case analysis: editing it reruns the analyses (and
# what is built from them), never a simulation.
ANALYSIS_CODE = sorted(str(path) for path in Path(sphstudy.analysis.__file__).parent.glob("*.py"))
ANALYSIS_CODE.append(str(Path(sphstudy.analysis.__file__).parents[1] / "atomizer" / "gas_quality.py"))
