#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The paper's Figure 3 from Python: the lower-left corner's path under the open-loop optimum
(solid) and under the surrogate feedback law (dashed), for x0,1, x0,2 (left) and x0,3 (right).

    PYTHONPATH=build/python python3 examples/python/figure3.py [CONFIG] [OUT.png]

Trains the surrogate first (kfb data + kfb train into results/, cached: instant the second
time). CONFIG: a config file (default: the benchmark's).
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402 (after the backend is chosen)

import kernelfeedback as kfb  # noqa: E402

config = sys.argv[1] if len(sys.argv) > 1 else None
kfb.data(config, "results/data")
kfb.train(config, "results/data", "results/surrogate.kfbs")
model = kfb.GstModel(config)
law = kfb.SurrogateLaw(kfb.Surrogate.load("results/surrogate.kfbs"), model)

fig, panels = plt.subplots(1, 2, figsize=(11, 4.5))
for panel, starts in zip(panels, [[(8, 4, 0, 0), (9, 0, 0, 0)], [(8, 4, 0, -10)]]):
    for start in starts:
        x0 = model.start_state(*start)
        optimum, loop = kfb.open_loop(model, x0), kfb.closed_loop(model, law, x0)
        line, = panel.plot(*optimum.x[:2], label=f"{list(start)} open loop")
        panel.plot(*loop.x[:2], "--", color=line.get_color(), label=f"{list(start)} surrogate")
    ball = model.config["obstacle"]
    panel.add_patch(plt.Circle(ball["center"], ball["radius"], color="0.8"))
    panel.set(aspect="equal", xlabel="x of the lower-left corner")
    panel.legend(fontsize="small")
panels[0].set_ylabel("y of the lower-left corner")
fig.savefig(sys.argv[2] if len(sys.argv) > 2 else "fig3-python.png", dpi=120)
