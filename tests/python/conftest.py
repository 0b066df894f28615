"""Shared scenes of the psdr_restir tests: small ones, so that every test runs in seconds."""
import os

import pytest

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TEXTURE_DEMO = os.path.join(SOURCE, "data", "optimize", "texture_demo")


def lit_floor(albedo=(0.5, 0.4, 0.3), box=None, size=12):
    """A floor under a square light, seen from above (tests/support/scenes.cpp's floorUnderLight),
    with a box hanging over it when `box` is its translation."""
    shapes = [{"name": "floor", "type": "rectangle", "size": [4, 4], "material": "floor"},
              {"name": "light", "type": "rectangle", "size": [1, 1], "emitter": {"radiance": [5, 4, 3]},
               "transform": {"translate": [0.1, 0, 1], "rotate": {"axis": [1, 0, 0], "angle_deg": 180}}}]
    if box is not None:
        shapes.append({"name": "box", "type": "cube", "size": 0.2, "material": "floor",
                       "transform": {"translate": list(box)}})
    return {"camera": {"eye": [0.3, 0.2, 0.8], "target": [0.3, 0.2, 0.0], "fov_y_deg": 70,
                       "width": size, "height": size},
            "materials": {"floor": {"type": "diffuse", "albedo": list(albedo)}},
            "shapes": shapes}


@pytest.fixture
def painting():
    """The texture demo's scene at 16x16 with its 32x32 canvas texture selected."""
    import psdr_restir
    return psdr_restir.load(os.path.join(TEXTURE_DEMO, "painting.json"), parameters=["canvas.albedo"],
                            resolution=(16, 16))
