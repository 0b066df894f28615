"""Recovers the 32x32 texture of data/optimize/texture_demo from one 64x64 view with ReSTIR,
torch.optim.Adam and a total-variation prior, with the demo's settings (its config.json).
Usage: texture_recovery.py [ITERATIONS=150]. Prints the texture's RMSE against the truth."""
import os
import sys

import torch

import psdr_restir
from psdr_restir.torch import render

demo = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "optimize", "texture_demo")
iterations = int(sys.argv[1]) if len(sys.argv) > 1 else 150
truth_scene = psdr_restir.load(os.path.join(demo, "target.json"), parameters=["canvas.albedo"])
truth = torch.from_numpy(truth_scene["canvas.albedo"])
target = torch.from_numpy(psdr_restir.render(truth_scene, spp=256, method="ris", seed=7))
scene = psdr_restir.load(os.path.join(demo, "painting.json"), parameters=["canvas.albedo"])
albedo = torch.tensor(scene["canvas.albedo"], requires_grad=True)
adam = torch.optim.Adam([albedo], lr=0.03)
schedule = torch.optim.lr_scheduler.StepLR(adam, step_size=75, gamma=0.5)  # halved every 75 steps
options = dict(spp=2, method="restir", candidates=4, seed=1)
for _ in range(8):
    psdr_restir.render(scene, **options)  # burn-in: the reservoirs fill before the first step


def total_variation(t):
    return (t[1:] - t[:-1]).abs().mean() + (t[:, 1:] - t[:, :-1]).abs().mean()


print(f"texture RMSE at the start: {((albedo - truth) ** 2).mean().sqrt().item():.4f}")
for step in range(iterations):
    adam.zero_grad()
    image = render(scene, **options, **{"canvas.albedo": albedo})
    (((image - target) ** 2).mean() + 1e-5 * total_variation(albedo)).backward()
    adam.step()
    schedule.step()
    with torch.no_grad():
        albedo.clamp_(0.0, 1.0)  # the albedo bounds of psdr-restir optimize
print(f"texture RMSE after {iterations} steps: {((albedo - truth) ** 2).mean().sqrt().item():.4f}")
