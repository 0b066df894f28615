"""Parameters by name as NumPy arrays: shapes, a round trip through the scene, and the inputs a
user gets wrong, each a ValueError that says what is wrong."""
import numpy as np
import pytest

import psdr_restir
from conftest import SOURCE, lit_floor


def test_parameters_have_their_shapes_and_values(painting):
    values = painting.parameters()
    assert list(values) == ["canvas.albedo"]
    albedo = values["canvas.albedo"]
    assert albedo.shape == (32, 32, 3) and albedo.dtype == np.float32
    assert np.all(albedo > 0.1) and np.all(albedo < 0.9)  # grey_32.png
    assert psdr_restir.load(lit_floor(), parameters="floor.albedo").parameter_names == ["floor.albedo"]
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


def test_the_derivative_image_of_an_albedo_is_the_image_over_it():
    # With path tracing a pixel is linear in the floor's albedo, and the derivative pass draws the
    # samples of the scene's last render (same options, same frame): dI_r/da_r = I_r / a_r.
    scene = psdr_restir.load(lit_floor(), parameters=["floor.albedo"])
    image = psdr_restir.render(scene, spp=4, method="pt", seed=3)
    derivative = psdr_restir.derivative_image(scene, "floor.albedo.r", spp=4, method="pt", seed=3)
    assert derivative.shape == (12, 12, 3) and image[..., 0].max() > 0.1
    np.testing.assert_allclose(derivative[..., 0], image[..., 0] / 0.5, rtol=1e-5, atol=1e-6)
    np.testing.assert_array_equal(derivative[..., 1:], 0.0)
    with pytest.raises(ValueError, match="floor.albedo.w"):
        psdr_restir.derivative_image(scene, "floor.albedo.w")


def test_the_scene_carries_restir_reservoirs_from_one_step_to_the_next():
    # A ReSTIR pass with an empty history is streaming RIS bit for bit; the second pass of the
    # same scene reuses the first one's reservoirs (after update()), so it differs from RIS.
    restir, ris = (psdr_restir.load(lit_floor(box=(0.3, 0.2, 0.3)), parameters=["box.translate"]) for _ in range(2))
    images = {}
    for step in range(2):
        for scene, method in ((restir, "restir"), (ris, "ris")):
            images[method, step] = psdr_restir.render(scene, spp=1, method=method, seed=11)
            psdr_restir.gradient(scene, images[method, step] - 0.1, spp=1, method=method, seed=11)
            scene["box.translate"] = scene["box.translate"] + np.float32([0.01, 0, 0])
            scene.update()
    np.testing.assert_array_equal(images["restir", 0], images["ris", 0])
    assert np.mean(images["restir", 1] != images["ris", 1]) > 0.1


def test_mitsuba_xml_and_gltf_load_as_the_loaders_allow():
    scene = psdr_restir.load(f"{SOURCE}/data/assets/scenes/cbox_mitsuba3/cbox.xml", defines={"res": "16"})
    assert scene.resolution() == (16, 16) and psdr_restir.render(scene, spp=1).shape == (16, 16, 3)
    with pytest.raises(psdr_restir.Error, match="BoxTextured.glb: the scene has no emitter"):
        psdr_restir.load(f"{SOURCE}/data/scenes/gltf_box/BoxTextured.glb")  # a model without light
    with pytest.raises(ValueError, match="apply to scene files"):
        psdr_restir.load(lit_floor(), resolution=(8, 8))
