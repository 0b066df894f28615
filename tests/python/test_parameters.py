"""Parameters by name as NumPy arrays: shapes, a round trip through the scene, and the inputs a
user gets wrong, each a ValueError that says what is wrong."""
import numpy as np
import pytest

import psdr_restir
from conftest import lit_floor


def test_parameters_have_their_shapes_and_values(painting):
    values = painting.parameters()
    assert list(values) == ["canvas.albedo"]
    albedo = values["canvas.albedo"]
    assert albedo.shape == (32, 32, 3) and albedo.dtype == np.float32
    assert np.all(albedo > 0.1) and np.all(albedo < 0.9)  # grey_32.png
    floor = psdr_restir.load(lit_floor(box=(0.3, 0.2, 0.3)), parameters=["box.translate", "floor.albedo"])
    np.testing.assert_array_equal(floor["box.translate"], np.float32([0.3, 0.2, 0.3]))
    np.testing.assert_array_equal(floor["floor.albedo"], np.float32([0.5, 0.4, 0.3]))


def test_values_round_trip_and_update_changes_the_image(painting):
    before = psdr_restir.render(painting, spp=1, method="pt")
    new = np.random.default_rng(1).uniform(0.0, 1.0, (32, 32, 3))  # float64, taken as float32
    painting["canvas.albedo"] = new
    np.testing.assert_array_equal(painting["canvas.albedo"], new.astype(np.float32))
    painting.update()
    after = psdr_restir.render(painting, spp=1, method="pt")
    assert after.shape == (16, 16, 3) and after.dtype == np.float32
    assert np.abs(after - before).max() > 0.01


def test_a_dict_renders_as_the_same_scene_from_a_file(tmp_path):
    import json
    path = tmp_path / "floor.json"
    path.write_text(json.dumps(lit_floor()))
    a = psdr_restir.render(psdr_restir.load(str(path)), spp=2, seed=5)
    b = psdr_restir.render(psdr_restir.load(lit_floor()), spp=2, seed=5)
    np.testing.assert_array_equal(a, b)


def test_an_unknown_parameter_name_is_a_value_error_naming_the_choices(painting):
    with pytest.raises(ValueError, match="did you mean 'canvas.albedo'"):
        painting["canvas.albedoo"]
    with pytest.raises(ValueError, match="not a selected parameter"):
        painting["wall.albedo"] = np.zeros(3)
    with pytest.raises(ValueError, match="canvas.albedoo"):
        psdr_restir.load(lit_floor(), parameters=["canvas.albedoo"])
    with pytest.raises(ValueError, match="floor.albedoo"):
        psdr_restir.gradient(painting, np.zeros((16, 16, 3)), params=["floor.albedoo"])


def test_a_wrong_shape_dtype_or_value_is_a_value_error(painting):
    with pytest.raises(ValueError, match=r"canvas.albedo: needs shape \(32, 32, 3\), not \(32, 32\)"):
        painting["canvas.albedo"] = np.zeros((32, 32))
    with pytest.raises(ValueError, match="floating-point array, not dtype int64"):
        painting["canvas.albedo"] = np.zeros((32, 32, 3), dtype=np.int64)
    bad = np.full((32, 32, 3), 0.5)
    bad[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match=r"value 102 \(in C order\) is nan, not finite"):
        painting["canvas.albedo"] = bad
    np.testing.assert_array_less(0.0, painting["canvas.albedo"])  # a refused value leaves the scene as it was
    painting["canvas.albedo"] = np.full((32, 32, 3), -0.5)
    with pytest.raises(ValueError, match="negative"):
        painting.update()
    psdr_restir.render(painting, spp=1)
    with pytest.raises(ValueError, match=r"adjoint image: needs shape \(16, 16, 3\)"):
        psdr_restir.gradient(painting, np.zeros((16, 15, 3)), spp=1)


def test_library_errors_are_one_line_value_errors(tmp_path):
    with pytest.raises(psdr_restir.Error) as missing:
        psdr_restir.load(str(tmp_path / "nowhere.json"))
    assert "nowhere.json" in str(missing.value) and "\n" not in str(missing.value)
    assert isinstance(missing.value, ValueError)
    scene = psdr_restir.load(lit_floor(), parameters=["floor.albedo"])
    with pytest.raises(ValueError, match="render"):
        psdr_restir.gradient(scene, np.zeros((12, 12, 3)))  # no render to differentiate yet
    with pytest.raises(ValueError, match="restirr"):
        psdr_restir.render(scene, method="restirr")
    with pytest.raises(ValueError, match="camera 1"):
        psdr_restir.render(scene, camera=1)


def test_faces_index_the_vertices():
    scene = psdr_restir.load(lit_floor(box=(0, 0, 0.3)), parameters=["box.vertices"])
    faces = scene.faces("box")
    assert faces.shape == (12, 3) and faces.max() == len(scene["box.vertices"]) - 1
    with pytest.raises(ValueError, match="boxx: not a shape"):
        scene.faces("boxx")
