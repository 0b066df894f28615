"""A sphere's mesh reshaped into an ellipsoid: Adam on ball.vertices with a uniform Laplacian on the
scene's faces. Usage: mesh_optimisation.py [ITERATIONS=80]; prints the mean distance to the ellipsoid."""
import sys

import torch
import psdr_restir
from psdr_restir.torch import render


def scene(scale):
    return psdr_restir.load({
        "camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 35, "width": 32, "height": 32},
        "materials": {"grey": {"type": "diffuse", "albedo": 0.5}},
        "shapes": [
            {"name": "ball", "type": "sphere", "radius": 0.3, "subdivisions": 2, "material": "grey",
             "transform": {"scale": scale}},
            {"name": "panel", "type": "rectangle", "size": [3, 3], "emitter": {"radiance": [1, 1, 1]},
             "transform": {"translate": [0, 0, -1]}},
            {"name": "light", "type": "rectangle", "size": [0.5, 0.5], "emitter": {"radiance": [8, 8, 8]},
             "transform": {"translate": [0.5, 0.5, 2], "rotate": {"axis": [1, 0, 0], "angle_deg": 180}}}]},
        parameters=["ball.vertices"])


iterations, axes = int(sys.argv[1]) if len(sys.argv) > 1 else 80, torch.tensor([1.3, 0.8, 1.0])
target = torch.from_numpy(psdr_restir.render(scene(axes.tolist()), spp=256, method="pt", seed=7))
ball = scene([1, 1, 1])
vertices = torch.tensor(ball["ball.vertices"], requires_grad=True)
faces = torch.from_numpy(ball.faces("ball").astype("int64"))  # (triangles, 3) vertex indices
edges = torch.cat([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]).T  # both ways on a closed mesh
degree = torch.zeros(len(vertices)).index_add_(0, edges[0], torch.ones(edges.shape[1]))[:, None]
laplacian = lambda v: v - torch.zeros_like(v).index_add_(0, edges[0], v[edges[1]]) / degree  # noqa: E731
error = lambda: 0.3 * ((vertices.detach() / (0.3 * axes)).norm(dim=1) - 1).abs().mean().item()  # noqa: E731
adam = torch.optim.Adam([vertices], lr=0.001)
print(f"distance to the ellipsoid at the start: {error():.4f}")
for step in range(iterations):
    adam.zero_grad()
    image = render(ball, spp=8, method="ris", seed=1, **{"ball.vertices": vertices})  # boundary terms too
    (((image - target) ** 2).mean() + 0.1 * (laplacian(vertices) ** 2).sum(dim=1).mean()).backward()
    adam.step()
print(f"distance to the ellipsoid after {iterations} steps: {error():.4f}")
