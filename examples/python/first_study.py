#!/usr/bin/python3
"""A first polydispersity study from Python (docs/PYTHON.md): the bulk modulus K at the peak
against delta (the paper's Fig. 1), over a few packings of the paper's system per delta.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/first_study.py [OUT] [--tiny]

OUT defaults to runs/first-study (12 runs of 1000 grains, 1.5 minutes on one core); --tiny
(CI) runs one 200-grain packing per delta for three short cycles. Run it again after Ctrl-C:
finished runs are kept, the interrupted one is resumed."""
import statistics
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import granular_solids as gs

args = [a for a in sys.argv[1:] if a != "--tiny"]
out = Path(args[0] if args else "runs/first-study")
tiny = "--tiny" in sys.argv
base = gs.Config({"packing.grains": 200, "packing.width": 20.0, "packing.height": 80.0,
                  "compaction.wall_speed": 10.0, "compaction.relax_max_time": 0.003,
                  "loading.inertial_number": 1e-2, "loading.samples_per_branch": 20,
                  "loading.max_cycles": 3, "loading.min_cycles": 3} if tiny else {})
deltas, seeds = [0.1, 0.3, 0.5, 0.7], range(1, 2 if tiny else 4)
K, sem = [], []
for delta in deltas:
    k = []
    for seed in seeds:
        cfg = base.copy()
        cfg["packing.polydispersity"], cfg["packing.seed"] = delta, seed
        run_dir = out / f"delta{delta}_seed{seed}"
        run = gs.resume(run_dir) if (run_dir / "run.toml").exists() else gs.run(cfg, run_dir)
        k.append(gs.analyze(run)["modulus.K_peak"].value)  # Pa, Eq. (1) at the last cycle's peak
    K.append(statistics.mean(k))
    sem.append(statistics.stdev(k) / len(k) ** 0.5 if len(k) > 1 else 0.0)
    print(f"delta {delta}: K_peak = {K[-1]:.4g} +- {sem[-1]:.2g} Pa ({len(k)} packings)")

plt.errorbar(deltas, K, yerr=sem, marker="o", capsize=3)
plt.xlabel("polydispersity delta")
plt.ylabel("K at the peak [Pa]")
plt.title(f"Bulk modulus against polydispersity ({len(seeds)} packings per delta)")
plt.savefig(out / "K_vs_delta.png", dpi=120)
print("written:", out / "K_vs_delta.png")
