"""psdr-restir from Python: load a scene, read and set its parameters by name as NumPy arrays,
render, and take dL/dθ for a given dL/dI (docs/python.md). psdr_restir.torch wraps the same
passes as a torch.autograd.Function.

    scene = psdr_restir.load("painting.json", parameters=["canvas.albedo"])
    image = psdr_restir.render(scene, spp=4, method="restir")        # (H, W, 3) float32
    grads = psdr_restir.gradient(scene, 2 * (image - target), spp=4, method="restir")
    scene["canvas.albedo"] = scene["canvas.albedo"] - 0.1 * grads["canvas.albedo"]
    scene.update()

The scene carries ReSTIR's reservoirs from one render to the next (re-evaluated on the new
geometry at update()), so a loop over one scene object reuses samples across steps, as the
command-line optimiser does. A gradient or derivative pass takes the options of the render it
differentiates. Errors are psdr_restir.Error, a ValueError, with the library's one-line message.
"""
import json
import os

from . import _core
from ._core import Error, Options, Scene

__all__ = ["Error", "Options", "Scene", "load", "parameters", "render", "gradient", "derivative_image"]


def load(source, parameters=(), directory=None, resolution=None, defines=None):
    """A Scene from a file (scene JSON, Mitsuba XML, glTF) or a dict in the scene JSON format,
    with `parameters` (names such as "canvas.albedo", "box.translate") selected for
    differentiation. A dict's relative file names are taken from `directory` (default: the
    working directory); `resolution` (height, width) and Mitsuba `defines` apply to files."""
    parameters = [parameters] if isinstance(parameters, str) else list(parameters)
    if isinstance(source, dict):
        if resolution is not None or defines:
            raise ValueError("load: resolution and defines apply to scene files, not to a dict")
        return Scene.load_json(json.dumps(source), parameters, directory or os.getcwd())
    size = None if resolution is None else (resolution[1], resolution[0])
    return Scene.load_file(os.fspath(source), parameters, size, dict(defines or {}))


def parameters(scene):
    """{name: current value} of the selected parameters, each a NumPy float32 array of its shape
    (a texture's albedo is (height, width, 3), vertices (n, 3), a translation (3,))."""
    return {name: scene[name] for name in scene.parameter_names}


Scene.parameters = parameters


def render(scene, **options):
    """The sampling pass: the (H, W, 3) float32 image. The options, here and below, are those of
    Options: spp=16, method="ris" ("pt", "ris", "restir"), seed=1, camera=0, candidates=8,
    antithetic=0."""
    return _core.render(scene, Options(**options))


def gradient(scene, adjoint_image, params=None, **options):
    """dL/dθ for dL/dI = `adjoint_image` ((H, W, 3) floats) at the samples of the last render, which
    must have had the same options: {name: float64 array of the parameter's shape} for `params`
    (default: every selected parameter)."""
    names = scene.parameter_names if params is None else list(params)
    return _core.gradient(scene, adjoint_image, names, Options(**options))


def derivative_image(scene, scalar, **options):
    """dI/dθ of one scalar of a selected parameter ("knot.translate.x", "paint.albedo[3].g") per
    pixel, as an (H, W, 3) float32 array."""
    return _core.derivative_image(scene, scalar, Options(**options))
