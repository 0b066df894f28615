"""psdr_restir.torch.render as a torch.autograd.Function: its gradients against central
differences of the same loss, and the tensors it refuses."""
import numpy as np
import pytest
import torch

import psdr_restir
import psdr_restir.torch as pt
from conftest import TEXTURE_DEMO, lit_floor

# With path tracing the samples do not depend on the albedo, and every pixel is linear in it (the
# texture's bilinear lookup included), so the L2 loss below is exactly quadratic in θ: its central
# differences are exact for any h, and a fresh scene per evaluation draws the same samples (its
# first frame). What remains is rounding: float32 pixels summed in double, against a gradient
# taken on the same samples. Relative 1e-4 is ~70x the 1.5e-6 measured, and fails for any
# missing factor or wrong texel.
OPTIONS = dict(spp=4, method="pt", seed=3)
RTOL = 1e-4


def loss_of(image, target):
    return ((image.double() - target) ** 2).sum()


def check_against_central_differences(make_scene, name, theta, target, count, h=0.05):
    """The `count` scalars of largest |dL/dθ| against their central differences."""
    theta = torch.tensor(theta, dtype=torch.float64, requires_grad=True)
    loss_of(pt.render(make_scene(), **OPTIONS, **{name: theta}), target).backward()
    largest = theta.grad.abs().flatten().argsort(descending=True)[:count]
    for index in (np.unravel_index(i.item(), theta.shape) for i in largest):
        def loss_at(step):
            moved = theta.detach().clone()
            moved[index] += step
            return loss_of(pt.render(make_scene(), **OPTIONS, **{name: moved}), target).item()
        central = (loss_at(h) - loss_at(-h)) / (2 * h)
        assert abs(central) > 1e-3, f"{name}{index}: the loss must depend on it"
        assert theta.grad[index].item() == pytest.approx(central, rel=RTOL), f"{name}{index}"
        print(f"{name}{index}: autograd {theta.grad[index].item():.9g}, central {central:.9g}")


def test_constant_albedo_gradient_matches_central_differences():
    target = torch.full((12, 12, 3), 0.3, dtype=torch.float64)
    scene = lambda: psdr_restir.load(lit_floor(), parameters=["floor.albedo"])  # noqa: E731
    check_against_central_differences(scene, "floor.albedo", [0.5, 0.4, 0.3], target, 3)


def test_texel_gradients_match_central_differences():
    def scene():
        return psdr_restir.load(f"{TEXTURE_DEMO}/painting.json", parameters=["canvas.albedo"], resolution=(16, 16))
    texture = np.random.default_rng(2).uniform(0.2, 0.8, (32, 32, 3))
    target = torch.full((16, 16, 3), 0.05, dtype=torch.float64)
    check_against_central_differences(scene, "canvas.albedo", texture, target, 4, h=0.1)


def test_gradients_come_back_in_the_tensors_dtype():
    scene = psdr_restir.load(lit_floor(), parameters=["floor.albedo"])
    albedo = torch.tensor([0.5, 0.4, 0.3], requires_grad=True)
    image = pt.render(scene, **OPTIONS, **{"floor.albedo": albedo})
    assert image.dtype == torch.float32 and image.shape == (12, 12, 3)
    image.sum().backward()
    assert albedo.grad.dtype == torch.float32 and torch.all(albedo.grad > 0)


def test_other_devices_and_a_stale_backward_are_refused():
    scene = psdr_restir.load(lit_floor(), parameters=["floor.albedo"])
    with pytest.raises(ValueError, match="on the CPU; the tensor is on meta"):
        pt.render(scene, **{"floor.albedo": torch.zeros(3, device="meta")})
    with pytest.raises(TypeError, match="needs a torch.Tensor"):
        pt.render(scene, **{"floor.albedo": [0.5, 0.5, 0.5]})
    albedo = torch.tensor([0.5, 0.4, 0.3], requires_grad=True)
    first = pt.render(scene, **OPTIONS, **{"floor.albedo": albedo})
    pt.render(scene, **OPTIONS, **{"floor.albedo": albedo})
    with pytest.raises(RuntimeError, match="rendered again"):
        first.sum().backward()
