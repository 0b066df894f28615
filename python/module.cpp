// psdr_restir._core: psdr::Session for Python (pybind11). The package's __init__.py and torch.py
// build the Pythonic API on it; docs/python.md describes it. Images and gradients leave as NumPy
// views of the arrays the library made (no copy); the GIL is released while a pass runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <psdr/psdr.h>

namespace py = pybind11;

namespace psdr {
namespace {

static_assert(sizeof(Color) == 3 * sizeof(float), "an Image is H x W x 3 contiguous floats");

// `value` moved to the heap and owned by the returned capsule, the base of the arrays that view it.
template <class T>
py::capsule owner(T&& value, T*& pointer) {
    pointer = new T(std::move(value));
    return py::capsule(pointer, [](void* p) { delete static_cast<T*>(p); });
}

py::array_t<float> toArray(Image image) {
    Image* held = nullptr;
    py::capsule base = owner(std::move(image), held);
    const auto w = py::ssize_t(held->width()), h = py::ssize_t(held->height()), c = py::ssize_t(sizeof(float));
    return py::array_t<float>({h, w, py::ssize_t(3)}, {w * 3 * c, 3 * c, c}, &held->pixels().data()->x, base);
}

std::string shapeText(const std::vector<py::ssize_t>& shape) {
    std::string text = "(";
    for (size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
    return text + (shape.size() == 1 ? ",)" : ")");
}

// `array` as C-contiguous float32 after checking what the user can get wrong: a dtype that is not
// floating point, another shape, a NaN or infinity. Each raises ValueError naming `what`.
py::array_t<float, py::array::c_style> checkedFloats(const py::array& array, const std::vector<py::ssize_t>& shape,
                                                     const std::string& what) {
    if (array.dtype().kind() != 'f')
        throw py::value_error(what + ": needs a floating-point array, not dtype " +
                              std::string(py::str(array.dtype())));
    const std::vector<py::ssize_t> given(array.shape(), array.shape() + array.ndim());
    if (given != shape) throw py::value_error(what + ": needs shape " + shapeText(shape) + ", not " + shapeText(given));
    auto floats = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
    const float* v = floats.data();
    for (py::ssize_t i = 0; i < floats.size(); ++i)
        if (!std::isfinite(v[i]))
            throw py::value_error(what + ": value " + std::to_string(i) + " (in C order) is " + std::to_string(v[i]) +
                                  ", not finite");
    return floats;
}

std::vector<py::ssize_t> shapeOf(const Session& session, const std::string& name) {
    const std::vector<size_t> shape = session.parameterShape(name);
    return {shape.begin(), shape.end()};
}

py::array_t<float> valueOf(const Session& session, const std::string& name) {
    const std::span<const float> values = session.parameter(name);
    py::array_t<float> array(shapeOf(session, name));
    std::memcpy(array.mutable_data(), values.data(), values.size_bytes());
    return array;
}

void setValue(Session& session, const std::string& name, const py::array& array) {
    const auto floats = checkedFloats(array, shapeOf(session, name), name);
    const std::span<float> values = session.parameter(name);
    std::memcpy(values.data(), floats.data(), values.size_bytes());
}

Image toImage(const py::array& array, const Camera& camera) {
    const auto floats = checkedFloats(array, {camera.height(), camera.width(), 3}, "adjoint image");
    Image image(camera.width(), camera.height());
    std::memcpy(image.pixels().data(), floats.data(), size_t(floats.size()) * sizeof(float));
    return image;
}

const Camera& cameraOf(const Session& session, int camera) {
    const auto& cameras = session.scene().cameras;
    if (camera < 0 || size_t(camera) >= cameras.size())
        throw py::value_error("camera " + std::to_string(camera) + ": the scene has " + std::to_string(cameras.size()) +
                              " camera(s)");
    return cameras[size_t(camera)];
}

GradientOptions makeOptions(int spp, const std::string& method, uint64_t seed, int camera, int candidates,
                            int antithetic) {
    GradientOptions o;
    o.method = parseMethod(method);
    o.spp = spp;
    o.seed = seed;
    o.camera = camera;
    o.ris.candidates = candidates;
    o.antithetic = antithetic;
    o.showProgress = false;
    if (spp < 1) throw py::value_error("spp: needs at least 1, not " + std::to_string(spp));
    if (candidates < 1) throw py::value_error("candidates: needs at least 1, not " + std::to_string(candidates));
    if (antithetic != 0 && antithetic != 2 && antithetic != 4)
        throw py::value_error("antithetic: needs 0, 2 or 4, not " + std::to_string(antithetic));
    return o;
}

py::dict gradientOf(Session& session, const py::array& adjoint, const std::vector<std::string>& names,
                    const GradientOptions& options) {
    for (const std::string& name : names) (void)shapeOf(session, name);  // unknown names fail before the pass
    const Image lossGradient = toImage(adjoint, cameraOf(session, options.camera));
    std::optional<ParameterGradients> gradients;
    {
        py::gil_scoped_release free;
        gradients.emplace(session.backward(lossGradient, options));
    }
    ParameterGradients* held = nullptr;
    py::capsule base = owner(std::move(*gradients), held);
    py::dict result;
    for (const std::string& name : names)
        result[py::str(name)] = py::array_t<double>(shapeOf(session, name), (*held)[name].data(), base);
    return result;
}

}  // namespace
}  // namespace psdr

PYBIND11_MODULE(_core, m) {
    using namespace psdr;
    m.doc() = "psdr-restir's Session (<psdr/psdr.h>) for Python; use the psdr_restir package.";
    // The library's one-line messages; every one is about an input (a file, a name, a value).
    py::register_exception<Error>(m, "Error", PyExc_ValueError);

    py::class_<GradientOptions>(m, "Options")
        .def(py::init(&makeOptions), py::arg("spp") = 16, py::arg("method") = "ris", py::arg("seed") = 1,
             py::arg("camera") = 0, py::arg("candidates") = 8, py::arg("antithetic") = 0)
        .def_property_readonly("spp", [](const GradientOptions& o) { return o.spp; })
        .def_property_readonly("camera", [](const GradientOptions& o) { return o.camera; });

    py::class_<Session>(m, "Scene", py::dynamic_attr())
        .def_static(
            "load_file",
            [](const std::filesystem::path& path, const std::vector<std::string>& parameters,
               std::optional<std::pair<int, int>> resolution, std::map<std::string, std::string> defines) {
                SceneLoadOptions load;
                load.defines = std::move(defines);
                if (resolution) load.resolution = glm::ivec2(resolution->first, resolution->second);
                return Session::fromFile(path, parameters, load);
            },
            py::arg("path"), py::arg("parameters"), py::arg("resolution") = py::none(),
            py::arg("defines") = std::map<std::string, std::string>{})
        .def_static("load_json", &Session::fromJson, py::arg("text"), py::arg("parameters"), py::arg("directory"))
        .def_property_readonly("parameter_names", &Session::parameterNames)
        .def_property_readonly("cameras", [](const Session& s) { return s.scene().cameras.size(); })
        .def(
            "resolution",
            [](const Session& s, int camera) {
                const Camera& c = cameraOf(s, camera);
                return std::pair(c.height(), c.width());
            },
            py::arg("camera") = 0)
        .def("shape", [](const Session& s, const std::string& name) { return py::tuple(py::cast(shapeOf(s, name))); })
        .def("__getitem__", &valueOf)
        .def("__setitem__", &setValue)
        .def("update", &Session::update)
        .def(
            "faces",
            [](const Session& s, const std::string& shape) {
                for (const Shape& candidate : s.scene().shapes)
                    if (candidate.name == shape) {
                        const auto& t = candidate.mesh.triangles;
                        py::array_t<uint32_t> faces({py::ssize_t(t.size()), py::ssize_t(3)});
                        std::memcpy(faces.mutable_data(), t.data(), t.size() * sizeof(t[0]));
                        return faces;
                    }
                throw py::value_error(shape + ": not a shape of the scene");
            },
            py::arg("shape"));

    m.def(
        "render",
        [](Session& s, const GradientOptions& options) {
            (void)cameraOf(s, options.camera);
            Image image;
            {
                py::gil_scoped_release free;
                image = s.render(options);
            }
            return toArray(std::move(image));
        },
        py::arg("scene"), py::arg("options"));
    m.def("gradient", &gradientOf, py::arg("scene"), py::arg("adjoint"), py::arg("names"), py::arg("options"));
    m.def(
        "derivative_image",
        [](const Session& s, const std::string& scalar, const GradientOptions& options) {
            (void)cameraOf(s, options.camera);
            Image image;
            {
                py::gil_scoped_release free;
                image = s.derivative(scalar, options);
            }
            return toArray(std::move(image));
        },
        py::arg("scene"), py::arg("scalar"), py::arg("options"));
}
