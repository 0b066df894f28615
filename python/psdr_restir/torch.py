"""psdr_restir.render as a torch.autograd.Function: parameters in as tensors, the image out as a
tensor, and loss.backward() runs the library's gradient pass with the incoming dL/dI.

    albedo = torch.tensor(scene["canvas.albedo"], requires_grad=True)
    image = psdr_restir.torch.render(scene, spp=4, method="restir", **{"canvas.albedo": albedo})
    ((image - target) ** 2).mean().backward()     # albedo.grad is dL/dθ

CPU tensors only. Each render writes the given tensors into the scene and update()s it; its
backward must come before the scene's next render (it replays that render's samples).
"""
import torch

from . import Options, _core


def _check(name, tensor):
    if not isinstance(tensor, torch.Tensor):
        raise TypeError(f"{name}: needs a torch.Tensor, not {type(tensor).__name__}")
    if tensor.device.type != "cpu":
        raise ValueError(f"{name}: psdr_restir renders on the CPU; the tensor is on {tensor.device} (use .cpu())")


class _Render(torch.autograd.Function):
    @staticmethod
    def forward(ctx, scene, options, names, *values):
        for name, value in zip(names, values):
            scene[name] = value.detach().numpy()
        scene.update()
        scene._renders = getattr(scene, "_renders", 0) + 1
        ctx.scene, ctx.options, ctx.names, ctx.render = scene, options, names, scene._renders
        ctx.dtypes = [value.dtype for value in values]
        return torch.from_numpy(_core.render(scene, options))

    @staticmethod
    @torch.autograd.function.once_differentiable
    def backward(ctx, image_gradient):
        if ctx.scene._renders != ctx.render:
            raise RuntimeError("psdr_restir.torch.render: backward after the scene rendered again; "
                               "call backward before the next render of the same scene")
        adjoint = image_gradient.detach().contiguous().numpy()
        gradients = _core.gradient(ctx.scene, adjoint, ctx.names, ctx.options)
        return (None, None, None, *(torch.from_numpy(gradients[name]).to(dtype)
                                    for name, dtype in zip(ctx.names, ctx.dtypes)))


def render(scene, spp=16, method="ris", seed=1, camera=0, candidates=8, antithetic=0, **parameters):
    """The (H, W, 3) float32 image tensor of `scene` with `parameters` ({name: tensor}, each of its
    parameter's shape) set; differentiable with respect to them. Options as psdr_restir.render."""
    for name, value in parameters.items():
        _check(name, value)
    options = Options(spp, method, seed, camera, candidates, antithetic)
    return _Render.apply(scene, options, list(parameters), *parameters.values())
