// Scene JSON version 1: see docs/scene-format.md for every field.
#include <algorithm>
#include <cfloat>
#include <map>
#include <set>
#include <sstream>

#include <psdr/core/error.h>
#include <psdr/core/input_file.h>
#include <psdr/core/io/gltf_loader.h>
#include <psdr/core/io/json_reader.h>
#include <psdr/core/io/mesh_io.h>
#include <psdr/core/io/mitsuba_loader.h>
#include <psdr/core/io/scene_loader.h>

namespace psdr {
namespace {

class SceneJsonLoader {
public:
    explicit SceneJsonLoader(const std::filesystem::path& path)
        : path_(path), dir_(path.parent_path()), document_(parseJsonFile(path)) {}
    // Scene JSON text named `source` in errors, its relative file names taken from `directory`.
    SceneJsonLoader(std::string_view text, const std::string& source, const std::filesystem::path& directory)
        : path_(source), dir_(directory), document_(parseJsonText(text, source)) {}

    Scene load() {
        const JsonReader root(document_, path_.string(), "");
        root.allowOnly({"version", "camera", "cameras", "materials", "shapes", "envmap", "comment"});
        if (root.has("version") && root["version"].integer(1, 1) != 1) root["version"].fail("unsupported version");
        scene_.source = path_.string();

        if (root.has("camera") == root.has("cameras")) root.fail("give exactly one of \"camera\" or \"cameras\"");
        if (root.has("camera")) {
            scene_.cameras.push_back(readCamera(root["camera"]));
        } else {
            const JsonReader cameras = root["cameras"];
            cameras.requireArray();
            if (cameras.size() == 0) cameras.fail("at least one camera is needed");
            for (size_t i = 0; i < cameras.size(); ++i) scene_.cameras.push_back(readCamera(cameras[i]));
        }
        if (root.has("materials")) readMaterials(root["materials"]);
        if (root.has("shapes")) {
            const JsonReader shapes = root["shapes"];
            shapes.requireArray();
            for (size_t i = 0; i < shapes.size(); ++i) readShape(shapes[i], i);
        }
        if (root.has("envmap")) readEnvmap(root["envmap"]);
        scene_.finalize();
        return std::move(scene_);
    }

private:
    std::filesystem::path resolve(const JsonReader& field) const {
        const std::filesystem::path file = field.string();
        const std::filesystem::path full = file.is_absolute() ? file : dir_ / file;
        if (!fileExists(full)) field.fail("file not found: " + full.string());
        try {
            checkInputFile(full);
        } catch (const Error& e) {
            field.fail(e.what());
        }
        return full;
    }

    Camera readCamera(const JsonReader& c) const {
        c.allowOnly({"eye", "target", "up", "fov_y_deg", "width", "height"});
        const Vec3 eye = c["eye"].vec3(), target = c["target"].vec3();
        if (const std::string problem = coordinateProblem(eye); !problem.empty()) c["eye"].fail("the eye " + problem);
        const Vec3 up = c.has("up") ? c["up"].vec3() : Vec3(0, 1, 0);
        const float fov = float(c["fov_y_deg"].positive());
        if (fov >= 180.0f) c["fov_y_deg"].fail("must be below 180 degrees");
        const int width = c["width"].integer(1, kMaxFilmSide), height = c["height"].integer(1, kMaxFilmSide);
        if (glm::length(target - eye) == 0.0f) c["target"].fail("target equals eye");
        if (glm::length(glm::cross(glm::normalize(target - eye), up)) < 1e-6f)
            c["up"].fail("up is parallel to the view direction");
        return Camera(eye, target, up, fov, width, height);
    }

    void readMaterials(const JsonReader& materials) {
        materials.requireObject();
        for (const auto& item : materials.json().items()) {
            const JsonReader m(item.value(), path_.string(), "materials." + item.key());
            if (item.key().empty() || item.key().find('.') != std::string::npos)
                m.fail("material names must be non-empty and contain no '.'");
            m.allowOnly({"type", "albedo"});
            const std::string type = m["type"].string();
            if (type != "diffuse") m["type"].fail("unknown material type '" + type + "' (supported: diffuse)");
            DiffuseMaterial material;
            material.name = item.key();
            material.albedo = readTexture(m["albedo"]);
            scene_.materials.push_back(std::move(material));
        }
    }

    Texture readTexture(const JsonReader& t) {
        if (!t.isObject()) return Texture(t.color());
        t.allowOnly({"texture", "scale"});
        const std::filesystem::path file = resolve(t["texture"]);
        auto image = std::make_shared<Image>(readImage(file));
        if (const auto negative = negativeTexel(*image))
            t["texture"].fail(file.filename().string() + ": " + *negative + "; an albedo must not be negative");
        if (t.has("scale")) {
            const Color scale = t["scale"].color();
            for (Color& c : image->pixels()) c *= scale;
        }
        return Texture(std::move(image));
    }

    Transform readTransform(const JsonReader& t) const {
        Transform transform;
        t.allowOnly({"matrix", "translate", "rotate", "scale"});
        if (t.has("matrix")) {
            if (t.has("translate") || t.has("rotate") || t.has("scale"))
                t.fail("give either \"matrix\" or translate/rotate/scale");
            const JsonReader m = t["matrix"];
            if (!m.isArray() || m.size() != 16) m.fail("expected 16 numbers (row-major 4x4)");
            Mat4 matrix;
            for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c) matrix[c][r] = float(m[size_t(r * 4 + c)].number());
            if (std::abs(glm::determinant(Mat3(matrix))) < 1e-12f) m.fail("matrix is singular");
            transform.matrix = matrix;
            return transform;
        }
        if (t.has("translate")) transform.translate = t["translate"].vec3();
        if (t.has("rotate")) {
            const JsonReader r = t["rotate"];
            r.allowOnly({"axis", "angle_deg"});
            transform.axis = r["axis"].vec3();
            if (glm::length(transform.axis) == 0.0f) r["axis"].fail("axis has zero length");
            transform.axis = glm::normalize(transform.axis);
            transform.angleDegrees = float(r["angle_deg"].number());
        }
        if (t.has("scale")) {
            const JsonReader s = t["scale"];
            transform.scale = s.isNumber() ? Vec3(float(s.number())) : s.vec3();
            if (transform.scale.x == 0.0f || transform.scale.y == 0.0f || transform.scale.z == 0.0f)
                s.fail("scale must not be zero");
            // The transform is inverted (normals): its determinant must be a normal float.
            const double determinant = std::abs(double(transform.scale.x) * transform.scale.y * transform.scale.z);
            if (!(determinant >= double(FLT_MIN) && determinant <= double(FLT_MAX))) {
                std::ostringstream text;
                text << "the product of the scale factors (" << determinant
                     << ") is beyond the float range: the transform is singular";
                s.fail(text.str());
            }
        }
        return transform;
    }

    TriangleMesh readGeometry(const JsonReader& s, const std::string& type) const {
        if (type == "rectangle") {
            const Vec2 size = s["size"].vec2();
            if (!(size.x > 0.0f && size.y > 0.0f)) s["size"].fail("sizes must be positive");
            return makeRectangle(size.x, size.y);
        }
        if (type == "disk") {
            const int segments = s.has("segments") ? s["segments"].integer(3, 1 << 16) : 64;
            return makeDisk(float(s["radius"].positive()), segments);
        }
        if (type == "cube") return makeCube(float(s["size"].positive()));
        if (type == "sphere") {
            const int subdivisions = s.has("subdivisions") ? s["subdivisions"].integer(0, 8) : 3;
            return makeSphere(float(s["radius"].positive()), subdivisions);
        }
        if (type == "mesh") {
            TriangleMesh mesh = readMeshFile(resolve(s["file"]));
            if (s.has("vertex_normals")) {
                mesh.useVertexNormals = s["vertex_normals"].boolean();
                if (mesh.useVertexNormals && mesh.cornerNormals.empty())
                    s["vertex_normals"].fail("the mesh file has no normals");
            }
            return mesh;
        }
        s["type"].fail("unknown shape type '" + type + "' (supported: rectangle, disk, cube, sphere, mesh)");
    }

    void readShape(const JsonReader& s, size_t index) {
        s.allowOnly({"name", "type", "size", "radius", "segments", "subdivisions", "file", "vertex_normals", "material",
                     "emitter", "transform"});
        Shape shape;
        shape.name = s.has("name") ? s["name"].string() : "shape" + std::to_string(index);
        if (shape.name.empty() || shape.name.find('.') != std::string::npos)
            s["name"].fail("names must be non-empty and contain no '.'");
        if (!names_.insert(shape.name).second) s["name"].fail("duplicate shape name '" + shape.name + "'");
        shape.mesh = readGeometry(s, s["type"].string());
        if (s.has("transform")) shape.mesh.transform = readTransform(s["transform"]);
        shape.mesh.updateWorldPositions();
        checkWorldPositions(shape.mesh.positions, path_.string(),
                            s.has("transform") ? s["transform"].path() : s.path());
        if (s.has("material")) {
            const std::string name = s["material"].string();
            shape.material = scene_.findMaterial(name);
            if (shape.material < 0) s["material"].fail("unknown material '" + name + "'");
        }
        if (s.has("emitter")) {
            const JsonReader e = s["emitter"];
            e.allowOnly({"radiance", "exponent", "smooth"});
            AreaEmitter emitter;
            emitter.radiance = e["radiance"].color();
            emitter.exponent = e.has("exponent") ? float(e["exponent"].nonNegative()) : 0.0f;
            if (e.has("smooth")) {
                const double width = e["smooth"].positive();
                if (width > 0.5) e["smooth"].fail("must be in (0, 0.5] (falloff width as a fraction of the side)");
                if (s["type"].string() != "rectangle") e["smooth"].fail("only rectangle emitters can be smooth");
                emitter.smoothWidth = float(width);
            }
            emitter.mesh = int(scene_.shapes.size());
            shape.emitter = int(scene_.emitters.size());
            scene_.emitters.push_back(emitter);
        }
        if (shape.material < 0 && shape.emitter < 0) s.fail("shape has neither a material nor an emitter");
        scene_.shapes.push_back(std::move(shape));
    }

    void readEnvmap(const JsonReader& e) {
        e.allowOnly({"file", "scale", "rotate"});
        auto image = std::make_shared<Image>(readImage(resolve(e["file"])));
        const float scale = e.has("scale") ? float(e["scale"].nonNegative()) : 1.0f;
        const float rotate = e.has("rotate") ? float(e["rotate"].number()) : 0.0f;
        scene_.envmap = std::make_shared<EnvironmentMap>(std::move(image), scale, rotate);
    }

    std::filesystem::path path_, dir_;
    nlohmann::json document_;
    Scene scene_;
    std::set<std::string> names_;
};

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

// -D sets the <default>s of Mitsuba XML; a scene of another format has none to set.
void refuseDefines(const std::string& source, const SceneLoadOptions& options, const std::string& format) {
    if (!options.defines.empty())
        fail(source, "-D", "only Mitsuba XML scenes have <default> parameters to set (this is a " + format + " scene)");
}

void applyResolution(Scene& scene, const SceneLoadOptions& options) {
    if (options.resolution)
        for (Camera& camera : scene.cameras) camera = camera.withFilmSize(options.resolution->x, options.resolution->y);
}

}  // namespace

Scene loadSceneJson(const std::filesystem::path& path) { return SceneJsonLoader(path).load(); }

Scene loadSceneJsonText(std::string_view json, const std::filesystem::path& directory,
                        const SceneLoadOptions& options) {
    refuseDefines(kInMemoryScene, options, "JSON");
    Scene scene = SceneJsonLoader(json, kInMemoryScene, directory).load();
    applyResolution(scene, options);
    return scene;
}

bool isMitsubaScene(const std::filesystem::path& path) { return lowerExtension(path) == ".xml"; }

Scene loadScene(const std::filesystem::path& path, const SceneLoadOptions& options) {
    if (!fileExists(path)) fail(path.string(), "", "file not found");
    const std::string ext = lowerExtension(path);
    const bool json = ext == ".json", gltf = ext == ".gltf" || ext == ".glb";
    if (isMitsubaScene(path)) return loadMitsubaScene(path, options);
    if (!json && !gltf)
        fail(path.string(), "", "unknown scene format '" + ext + "' (expected .json, .gltf, .glb or .xml)");
    refuseDefines(path.string(), options, json ? "JSON" : "glTF");
    Scene scene = json ? loadSceneJson(path) : loadGltfScene(path);
    applyResolution(scene, options);
    return scene;
}

}  // namespace psdr
