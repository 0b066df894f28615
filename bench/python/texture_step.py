#!/usr/bin/env python3
"""The texture demo's gradient step from Python against the same step in C++
(psdr-bench-texture-step), in one run: ROUNDS rounds, each STEPS timed steps of C++ then STEPS of
Python, so that both see the same machine load. Prints the median seconds per step of each, their
ratio (goal: Python <= 1.05x C++) and each round's ratio of medians, with the load average.
Usage: PYTHONPATH=build/python texture_step.py BUILD_DIR [ROUNDS=5] [STEPS=20]"""
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np

import psdr_restir

build = sys.argv[1]
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 20
demo = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "optimize", "texture_demo")
target = psdr_restir.render(psdr_restir.load(os.path.join(demo, "target.json")), spp=16, method="ris", seed=7)
scene = psdr_restir.load(os.path.join(demo, "painting.json"), parameters=["canvas.albedo"])
options = dict(spp=2, method="restir", candidates=4, seed=1)


def step():
    """As texture_step.cpp: render, the L2 loss's dL/dI, backward, a step on the texels, update."""
    image = psdr_restir.render(scene, **options)
    adjoint = 2.0 * (image - target) / image.size
    gradient = psdr_restir.gradient(scene, adjoint, **options)["canvas.albedo"]
    scene["canvas.albedo"] = np.clip(scene["canvas.albedo"] - gradient.astype(np.float32), 0.0, 1.0)
    scene.update()


step()  # the first step allocates the reservoirs, as in C++
load_before = os.getloadavg()[0]
cpp, python, ratios = [], [], []
for _ in range(rounds):
    run = subprocess.run([os.path.join(build, "bench", "python", "psdr-bench-texture-step"), str(steps)],
                         capture_output=True, text=True, check=True)
    cpp_round = json.loads(run.stdout)["seconds"]
    python_round = []
    for _ in range(steps):
        start = time.perf_counter()
        step()
        python_round.append(time.perf_counter() - start)
    cpp += cpp_round
    python += python_round
    ratios.append(statistics.median(python_round) / statistics.median(cpp_round))
c, p = statistics.median(cpp), statistics.median(python)
print(f"texture step, median of {len(cpp)}: C++ {1e3 * c:.2f} ms, Python {1e3 * p:.2f} ms, ratio {p / c:.3f}"
      f"; per round {', '.join(f'{r:.3f}' for r in ratios)}"
      f" (1-minute load average {load_before:.2f} before, {os.getloadavg()[0]:.2f} after; {os.cpu_count()} CPUs)")
