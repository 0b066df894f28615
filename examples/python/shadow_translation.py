"""Recovers where a box hangs from its shadow alone: the camera sees the lit floor, not the box.
torch.optim.Adam on box.translate, whose gradient needs the boundary terms (the shadow's edges).
Usage: shadow_translation.py [ITERATIONS=60]. Prints the translation's error."""
import sys

import torch

import psdr_restir
from psdr_restir.torch import render


def scene(box_at):
    return psdr_restir.load({
        "camera": {"eye": [0.6, 0, 1], "target": [0.6, 0, 0], "up": [0, 1, 0], "fov_y_deg": 50,
                   "width": 32, "height": 32},
        "materials": {"white": {"type": "diffuse", "albedo": 0.7}},
        "shapes": [
            {"name": "floor", "type": "rectangle", "size": [4, 4], "material": "white"},
            {"name": "box", "type": "cube", "size": 0.3, "material": "white", "transform": {"translate": box_at}},
            {"name": "light", "type": "rectangle", "size": [0.4, 0.4], "emitter": {"radiance": [30, 30, 30]},
             "transform": {"translate": [-1, 0, 1.6], "rotate": {"axis": [1, 0, 0], "angle_deg": 180}}}]},
        parameters=["box.translate"])


iterations = int(sys.argv[1]) if len(sys.argv) > 1 else 60
truth = torch.tensor([0.0, 0.0, 0.5])
target = torch.from_numpy(psdr_restir.render(scene(truth.tolist()), spp=256, method="pt", seed=7))
box = scene([0.12, -0.1, 0.5])
translate = torch.tensor(box["box.translate"], requires_grad=True)
adam = torch.optim.Adam([translate], lr=0.01)
print(f"translation error at the start: {(translate - truth).norm().item():.4f}")
for step in range(iterations):
    adam.zero_grad()
    image = render(box, spp=8, method="ris", seed=1, **{"box.translate": translate})
    ((image - target) ** 2).mean().backward()
    adam.step()
print(f"translation error after {iterations} steps: {(translate - truth).norm().item():.4f}")
