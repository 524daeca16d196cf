"""Where a launcher run's files are, read from the index the launcher
writes into its output folder (runs.json; the layout is decided in one
place, sim_harness/launcher/run_folder.h). Scripts never build a run
folder's name themselves."""
import json
import os


def run_folder(out, cars, mode="active", eps=None):
    """The folder of the run with `cars` cars in `mode` (or the eps-sweep
    point `eps`) under `out`; FileNotFoundError naming what runs.json holds."""
    with open(os.path.join(out, "runs.json")) as index:
        runs = json.load(index)["runs"]
    for run in runs:
        if run["cars"] == cars and run["mode"] == mode and run.get("eps") == eps:
            return os.path.join(out, run["folder"])
    held = ", ".join(run["folder"] for run in runs) or "nothing"
    raise FileNotFoundError(f"{out}/runs.json has no run of {cars} cars in {mode}" +
                            (f" at eps {eps}" if eps is not None else "") + f" (it holds {held})")


def summary(out, cars, mode="active", eps=None):
    """The run's summary.json, parsed."""
    with open(os.path.join(run_folder(out, cars, mode, eps), "summary.json")) as f:
        return json.load(f)
