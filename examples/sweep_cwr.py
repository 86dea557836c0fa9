"""Sweep the wave height of the default case from Python and plot the capture width ratio.

    .venv/bin/pip install matplotlib
    .venv/bin/python examples/sweep_cwr.py            # writes output/sweep_cwr.png

The cases are independent, so the sweep fans out over threads (owc releases the GIL while it
solves); Case objects also pickle, for process pools or a Dask cluster.
"""
import concurrent.futures
import pathlib
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import owc_py  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
with open(ROOT / "cases" / "lab_buoy.toml", "rb") as f:
    base = tomllib.load(f)
base["solve"]["time_domain"] = False


def solve(height_m):
    data = {**base, "waves": {**base["waves"], "height_m": height_m}}
    case = owc_py.Case.from_dict(data, base_dir=ROOT / "cases")
    return height_m, owc_py.to_dataset(case.run_frequency_domain())


heights = [0.02, 0.05, 0.10, 0.15]
with concurrent.futures.ThreadPoolExecutor() as pool:
    results = list(pool.map(solve, heights))

fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
for ax, model in zip(axes, ["sdof", "mdof"]):
    for height, ds in results:
        period = 2 * 3.141592653589793 / ds["omega"]
        ax.plot(period, ds["capture_width_ratio"].sel(model=model), label=f"H = {height} m")
    ax.set_title(f"{model.upper()}, orifice (describing function)")
    ax.set_xlabel("wave period T (s)")
axes[0].set_ylabel("capture width ratio (-)")
axes[0].legend()
out = ROOT / "output" / "sweep_cwr.png"
out.parent.mkdir(exist_ok=True)
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"wrote {out}")
