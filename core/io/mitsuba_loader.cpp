// Mitsuba objects mapped onto our scene model; docs/mitsuba.md gives every convention and
// approximation. The XML itself (includes, $parameters, values, refs) is read by mitsuba_xml.
#include <psdr/core/io/mitsuba_loader.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <psdr/core/error.h>
#include <psdr/core/io/mesh_io.h>
#include <psdr/core/io/mitsuba_xml.h>

namespace psdr {
namespace {

using mitsuba::fail;
using mitsuba::Object;
using mitsuba::Property;
using mitsuba::warn;

constexpr float kDefaultReflectance = 0.5f;                     // Mitsuba's diffuse default, and the documented grey
constexpr int kDiskSegments = 128;                              // polygon area within 0.04% of the disk's
constexpr int kSphereSubdivisions = 4;                          // 5120 triangles, area within 0.2% of the sphere's
constexpr int kMaxBsdfNesting = 16;                             // wrappers inside wrappers; deeper means a ref cycle
constexpr int kConstantEnvWidth = 32, kConstantEnvHeight = 16;  // enough rows for sinθ sampling

// BSDFs we can only approximate: the property whose value becomes the diffuse albedo
// (nullptr: none, the documented grey).
struct Approximation {
    const char* type;
    const char* albedo;
};
constexpr Approximation kApproximations[] = {
    {"plastic", "diffuse_reflectance"},
    {"roughplastic", "diffuse_reflectance"},
    {"principled", "base_color"},
    {"principledthin", "base_color"},
    {"conductor", "specular_reflectance"},
    {"roughconductor", "specular_reflectance"},
    {"dielectric", nullptr},
    {"roughdielectric", nullptr},
    {"thindielectric", nullptr},
    {"hair", nullptr},
};
bool isOneOf(const std::string& s, std::initializer_list<const char*> names) {
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return s == n; });
}

// Our Transform of a Mitsuba matrix: translate/rotate/scale when the matrix is one (so that
// <shape>.translate and .rotate remain parameters), else the matrix itself.
Transform toTransform(const Mat4& m) {
    Transform t;
    if (m == Mat4(1.0f)) return t;
    Vec3 scale, columns[3];
    for (int i = 0; i < 3; ++i) {
        columns[i] = Vec3(m[i]);
        scale[i] = glm::length(columns[i]);
        columns[i] /= scale[i];
    }
    if (glm::determinant(Mat3(columns[0], columns[1], columns[2])) < 0.0f) {
        scale.x = -scale.x;
        columns[0] = -columns[0];
    }
    const glm::quat q = glm::quat_cast(Mat3(columns[0], columns[1], columns[2]));
    t.translate = Vec3(m[3]);
    t.scale = scale;
    t.angleDegrees = glm::degrees(glm::angle(q));
    t.axis = t.angleDegrees > 0.0f ? glm::axis(q) : Vec3(0, 0, 1);
    // Shears and projective rows do not decompose: keep those as matrices.
    const Mat4 back = t.toWorld();
    const float tolerance =
        1e-5f * std::max({1.0f, std::abs(scale.x), std::abs(scale.y), std::abs(scale.z), glm::length(t.translate)});
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!(std::abs(back[c][r] - m[c][r]) <= tolerance)) {
                Transform matrix;
                matrix.matrix = m;
                return matrix;
            }
    return t;
}

// Reverses a mesh's winding (and so its geometric normal and emitting side).
void flipNormals(TriangleMesh& mesh) {
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
        if (!mesh.cornerUVs.empty()) std::swap(mesh.cornerUVs[3 * t + 1], mesh.cornerUVs[3 * t + 2]);
        if (!mesh.cornerNormals.empty()) std::swap(mesh.cornerNormals[3 * t + 1], mesh.cornerNormals[3 * t + 2]);
    }
    for (Vec3& n : mesh.cornerNormals) n = -n;
}

// Parameter names are "<name>.<what>", so names must not contain '.'.
std::string sanitizedName(std::string name) {
    std::replace(name.begin(), name.end(), '.', '_');
    return name;
}

class MitsubaLoader {
public:
    MitsubaLoader(const std::filesystem::path& path, const SceneLoadOptions& options)
        : path_(path), document_(mitsuba::readMitsubaXml(path, options.defines)), resolution_(options.resolution) {}

    Scene load() {
        scene_.source = path_.string();
        for (const auto& object : document_.scene->children) readTopLevel(*object);
        scene_.finalize();
        return std::move(scene_);
    }

private:
    void readTopLevel(const Object& o) {
        if (o.tag == "sensor") {
            readSensor(o);
        } else if (o.tag == "shape") {
            readShape(o);
        } else if (o.tag == "emitter") {
            readEnvironment(o);
        } else if (o.tag == "integrator") {
            warn(o.where, o.describe() + " ignored: psdr-restir renders direct illumination only" +
                              (o.find("max_depth") ? " (max_depth is not honoured)" : ""));
        } else if (o.tag == "sampler" || o.tag == "film" || o.tag == "rfilter") {
            warn(o.where, o.describe() + " outside a <sensor> ignored");
        } else if (o.tag != "bsdf" && o.tag != "texture") {  // those are built when a shape uses them
            fail(o.where, o.describe() + " is not supported");
        }
    }

    // ---- sensors ------------------------------------------------------------------------------

    void readSensor(const Object& s) {
        if (s.type == "thinlens") {
            warn(s.where, s.describe() + " rendered as a pinhole (no depth of field)");
            s.ignore({"aperture_radius", "focus_distance"});
        } else if (s.type != "perspective") {
            fail(s.where, "sensor type '" + s.type + "' is not supported (perspective, thinlens)");
        }
        int width = 768, height = 576;  // Mitsuba's film defaults
        for (const auto& child : s.children) {
            if (child->tag == "film") {
                readFilm(*child, width, height);
            } else if (child->tag == "sampler") {
                warn(child->where, child->describe() + " ignored: the sample count comes from --spp");
                child->ignore({"sample_count", "seed"});
            } else {
                fail(child->where, child->describe() + " inside a <sensor> is not supported");
            }
        }
        if (resolution_) width = resolution_->x, height = resolution_->y;  // --resolution: fov_axis keeps its angle
        const float aspect = float(width) / float(height);
        const float fovY = verticalFov(s, aspect);

        // Mitsuba's camera looks along local +z with +y up; its film x runs along local −x.
        const Mat4 m = s.transform("to_world");
        const Vec3 eye(m[3]), forward(m[2]), up(m[1]), localX(m[0]);
        if (glm::length(forward) == 0.0f || glm::length(glm::cross(glm::normalize(forward), up)) < 1e-6f)
            fail(s.where, "the sensor's to_world is degenerate");
        const Camera camera(eye, eye + glm::normalize(forward), up, fovY, width, height);
        if (glm::dot(camera.right(), localX) > 0.0f)
            warn(s.where, "the sensor's to_world mirrors the image (a negative scale); rendered unmirrored");
        s.ignore({"near_clip", "far_clip", "focus_distance", "shutter_open", "shutter_close"});
        s.warnUnused();
        scene_.cameras.push_back(camera);
    }

    void readFilm(const Object& film, int& width, int& height) {
        if (film.type != "hdrfilm") warn(film.where, film.describe() + " read as an hdrfilm (width and height only)");
        width = film.integer("width", width);
        height = film.integer("height", height);
        if (width < 1 || width > kMaxFilmSide || height < 1 || height > kMaxFilmSide)
            fail(film.where, "film size " + std::to_string(width) + "x" + std::to_string(height) + " is out of range");
        for (const auto& filter : film.children)
            if (filter->tag == "rfilter" && filter->type != "box")
                warn(filter->where, filter->describe() + " rendered with a box pixel filter");
        film.ignore(
            {"pixel_format", "component_format", "file_format", "banner", "high_quality_edges", "sample_border"});
        film.warnUnused();
    }

    // Our camera takes the vertical field of view; Mitsuba's fov applies to fov_axis.
    static float verticalFov(const Object& s, float aspect) {
        if (s.find("fov") && s.find("focal_length")) fail(s.where, "give either fov or focal_length, not both");
        double fov = 0.0;
        std::string axis;
        if (s.find("fov")) {
            fov = s.number("fov");
            axis = s.string("fov_axis", "x");
            if (axis == "smaller") axis = aspect > 1.0f ? "y" : "x";
            if (axis == "larger") axis = aspect > 1.0f ? "x" : "y";
        } else {
            // 35 mm film equivalent: the focal length fixes the diagonal field of view.
            const std::string text = s.string("focal_length", "50mm");
            const double f = std::atof(text.c_str());
            if (!(f > 0.0)) fail(s.find("focal_length")->where, "bad focal_length '" + text + "' (expected e.g. 50mm)");
            fov = glm::degrees(2.0 * std::atan(std::sqrt(36.0 * 36.0 + 24.0 * 24.0) / (2.0 * f)));
            axis = "diagonal";
        }
        if (!(fov > 0.0 && fov < 180.0)) fail(s.where, "fov must be in (0, 180) degrees");
        const double t = std::tan(glm::radians(fov) / 2.0);
        double tanY = 0.0;
        if (axis == "x") tanY = t / aspect;
        else if (axis == "y")
            tanY = t;
        else if (axis == "diagonal")
            tanY = t / std::sqrt(1.0 + double(aspect) * aspect);
        else
            fail(s.find("fov_axis")->where, "fov_axis '" + axis + "' is not one of x, y, diagonal, smaller, larger");
        return float(glm::degrees(2.0 * std::atan(tanY)));
    }

    // ---- shapes -------------------------------------------------------------------------------

    void readShape(const Object& s) {
        Shape shape;
        shape.mesh = readGeometry(s);
        if (s.boolean("flip_normals", false)) flipNormals(shape.mesh);
        shape.mesh.transform = toTransform(s.transform("to_world"));
        shape.name =
            uniqueName(shapeNames_, !s.id.empty()        ? s.id
                                    : s.find("filename") ? std::filesystem::path(s.string("filename")).stem().string()
                                                         : s.type);

        const std::vector<const Object*> bsdfs = s.nested("bsdf"), emitters = s.nested("emitter");
        if (bsdfs.size() > 1) fail(s.where, s.describe() + " has more than one <bsdf>");
        if (emitters.size() > 1) fail(s.where, s.describe() + " has more than one <emitter>");
        shape.material = bsdfs.empty() ? defaultMaterial() : material(*bsdfs[0]);
        if (!emitters.empty()) {
            shape.emitter = int(scene_.emitters.size());
            scene_.emitters.push_back(areaEmitter(*emitters[0], int(scene_.shapes.size())));
        }
        for (const auto& child : s.children)
            if (child->tag != "bsdf" && child->tag != "emitter")
                fail(child->where, child->describe() + " inside a <shape> is not supported");
        s.warnUnused();
        if (shape.material < 0 && shape.emitter < 0) {
            warn(s.where, s.describe() + " with a null BSDF and no emitter is invisible; skipped");
            return;
        }
        scene_.shapes.push_back(std::move(shape));
    }

    TriangleMesh readGeometry(const Object& s) {
        if (s.type == "obj" || s.type == "ply") {
            const Property* filename = s.find("filename");
            if (!filename || filename->kind != Property::Kind::String)
                fail(s.where, s.describe() + " needs a <string name=\"filename\">");
            TriangleMesh mesh = readMeshFile(mitsuba::resolveFile(document_, *filename));
            // Mitsuba shades with the file's normals unless face_normals is set.
            mesh.useVertexNormals = !mesh.cornerNormals.empty() && !s.boolean("face_normals", false);
            // Both flip v on reading (OBJ's v = 0 is the image bottom); flip_tex_coords="false" undoes it.
            if (!s.boolean("flip_tex_coords", true))
                for (Vec2& uv : mesh.cornerUVs) uv.y = 1.0f - uv.y;
            return mesh;
        }
        if (s.type == "rectangle") {
            TriangleMesh mesh = makeRectangle(2.0f, 2.0f);
            // Mitsuba's uv is ((x+1)/2, (y+1)/2): (0,0), the image's top-left, at the corner (−1,−1).
            for (Vec2& uv : mesh.cornerUVs) uv.y = 1.0f - uv.y;
            return mesh;
        }
        if (s.type == "disk") return makeDisk(1.0f, kDiskSegments);
        if (s.type == "cube") return makeCube(2.0f);
        if (s.type == "sphere") {
            const float radius = float(s.number("radius", 1.0));
            if (!(radius > 0.0f)) fail(s.find("radius")->where, "the sphere radius must be positive");
            const Vec3 centre = s.vector("center", Vec3(0.0f));
            TriangleMesh mesh = makeSphere(radius, kSphereSubdivisions);
            for (Vec3& p : mesh.objectPositions) p += centre;
            mesh.useVertexNormals = true;  // Mitsuba's sphere is smooth
            return mesh;
        }
        fail(s.where, "shape type '" + s.type + "' is not supported (obj, ply, rectangle, disk, cube, sphere)");
    }

    AreaEmitter areaEmitter(const Object& e, int shape) const {
        if (e.type != "area") fail(e.where, "only area emitters can be attached to a shape, not " + e.describe());
        AreaEmitter emitter;
        emitter.radiance = colorProperty(e, "radiance", std::nullopt, false);
        emitter.mesh = shape;
        e.warnUnused();
        return emitter;
    }

    static std::string uniqueName(std::set<std::string>& used, const std::string& wanted) {
        const std::string base = sanitizedName(wanted.empty() ? "unnamed" : wanted);
        std::string name = base;
        for (int k = 2; !used.insert(name).second; ++k) name = base + "_" + std::to_string(k);
        return name;
    }

    // ---- materials ----------------------------------------------------------------------------

    int defaultMaterial() {
        if (defaultMaterial_ < 0) defaultMaterial_ = addMaterial("default", Texture(Color(kDefaultReflectance)));
        return defaultMaterial_;
    }

    int addMaterial(const std::string& name, Texture albedo) {
        DiffuseMaterial m;
        m.name = uniqueName(materialNames_, name);
        m.albedo = std::move(albedo);
        scene_.materials.push_back(std::move(m));
        return int(scene_.materials.size()) - 1;
    }

    // The material of a <bsdf> (built once, however many shapes share it); -1 for a null BSDF.
    int material(const Object& bsdf) {
        const auto cached = materials_.find(&bsdf);
        if (cached != materials_.end()) return cached->second;
        const std::optional<Texture> albedo = diffuseAlbedo(bsdf);
        const std::string name = materialName(bsdf);
        const int index = albedo ? addMaterial(name.empty() ? "bsdf" : name, *albedo) : -1;
        materials_.emplace(&bsdf, index);
        return index;
    }

    // The first id along a chain of wrappers (<bsdf type="twosided"><bsdf id="paint">...).
    static std::string materialName(const Object& b) {
        if (!b.id.empty()) return b.id;
        const std::vector<const Object*> nested = b.nested("bsdf");
        return nested.empty() ? "" : materialName(*nested[0]);
    }

    std::optional<Texture> diffuseAlbedo(const Object& b, int depth = 0) {
        if (b.tag != "bsdf") fail(b.where, b.describe() + " is not a <bsdf>");
        if (depth > kMaxBsdfNesting)
            fail(b.where, b.describe() + " is nested too deeply (do references form a cycle?)");
        if (b.type == "diffuse") {
            Texture albedo = textureProperty(b, "reflectance");
            b.warnUnused();
            return albedo;
        }
        if (b.type == "null") return std::nullopt;
        // Our diffuse BSDF is two-sided already; the other wrappers modify a nested BSDF we render.
        const bool wrapper = isOneOf(b.type, {"bumpmap", "normalmap", "mask", "blendbsdf"});
        if (b.type == "twosided" || wrapper) {
            const std::vector<const Object*> nested = b.nested("bsdf");
            if (nested.empty()) fail(b.where, b.describe() + " needs a nested <bsdf>");
            if (wrapper) warn(b.where, b.describe() + " approximated by its first nested BSDF");
            else if (nested.size() > 1)
                warn(b.where, b.describe() + " with a separate back-side BSDF: the front one is used on both sides");
            return diffuseAlbedo(*nested[0], depth + 1);
        }
        for (const Approximation& a : kApproximations) {
            if (b.type != a.type) continue;
            if (a.albedo && b.find(a.albedo)) {
                warn(b.where, b.describe() + " approximated as diffuse with its " + a.albedo);
                return textureProperty(b, a.albedo);
            }
            std::ostringstream grey;
            grey << kDefaultReflectance;
            warn(b.where, b.describe() + " approximated as grey diffuse (albedo " + grey.str() + ")");
            return Texture(Color(kDefaultReflectance));
        }
        fail(b.where, "BSDF type '" + b.type + "' is not supported");
    }

    // A reflectance: <rgb>, <float>, <spectrum>, or a bitmap <texture> (default: Mitsuba's 0.5).
    Texture textureProperty(const Object& owner, const std::string& name) {
        const Property* p = owner.find(name);
        if (p && p->kind == Property::Kind::Object) return bitmap(*p->object);
        return Texture(colorProperty(owner, name, Color(kDefaultReflectance), true));
    }

    // A colour property; spectra become linear sRGB, clamped to [0, 1] when `bounded` (reflectances)
    // and to ≥ 0 otherwise (radiance), as Mitsuba's RGB variants do.
    static Color colorProperty(const Object& owner, const std::string& name, std::optional<Color> fallback,
                               bool bounded) {
        const Property* p = owner.find(name);
        if (!p) {
            if (fallback) return *fallback;
            fail(owner.where, owner.describe() + " needs the property '" + name + "'");
        }
        switch (p->kind) {
            case Property::Kind::Float:
            case Property::Kind::Integer:
                if (p->number < 0.0) fail(p->where, "'" + name + "' must not be negative");
                return Color(float(p->number));
            case Property::Kind::Color:
                return p->vector;
            case Property::Kind::Spectrum: {
                const Color c = mitsuba::spectrumToLinearSrgb(p->spectrum);
                const Color clamped =
                    glm::clamp(c, Color(0.0f), Color(bounded ? 1.0f : std::numeric_limits<float>::max()));
                if (clamped != c) warn(p->where, "spectrum of '" + name + "' is out of the sRGB gamut; clamped");
                return clamped;
            }
            case Property::Kind::Object:
                fail(p->where, "'" + name + "' of " + owner.describe() + " cannot be a texture here");
            default:
                fail(p->where, "'" + name + "' of " + owner.describe() + " must be an <rgb>, <spectrum> or <float>");
        }
    }

    Texture bitmap(const Object& t) {
        if (t.tag != "texture" || t.type != "bitmap")
            fail(t.where, t.describe() + " is not supported (only <texture type=\"bitmap\">)");
        auto& image = images_[&t];
        if (!image) {
            const Property* filename = t.find("filename");
            if (!filename || filename->kind != Property::Kind::String)
                fail(t.where, t.describe() + " needs a <string name=\"filename\">");
            const std::filesystem::path path = mitsuba::resolveFile(document_, *filename);
            image = std::make_shared<Image>(readImage(path));
            if (const auto negative = negativeTexel(*image))
                fail(filename->where,
                     path.filename().string() + ": " + *negative + "; a reflectance must not be negative");
            // raw="true" keeps 8-bit values as they are: undo the sRGB decoding readImage did.
            std::string ext = path.extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
            if (t.boolean("raw", false) && !isOneOf(ext, {".exr", ".hdr", ".pfm"}))
                for (Color& c : image->pixels()) c = Color(linearToSrgb(c.x), linearToSrgb(c.y), linearToSrgb(c.z));
            if (t.string("filter_type", "bilinear") != "bilinear")
                warn(t.where, "filter_type ignored: textures are bilinear");
            if (t.string("wrap_mode", "repeat") != "repeat") warn(t.where, "wrap_mode ignored: textures repeat");
            t.warnUnused();
        }
        return Texture(image);
    }

    // ---- environment --------------------------------------------------------------------------

    void readEnvironment(const Object& e) {
        if (e.type == "area") {
            // Shapes that <ref> it give it a surface; without an id nothing can.
            if (e.id.empty()) warn(e.where, e.describe() + " outside a <shape> lights nothing; ignored");
            return;
        }
        if (e.type != "envmap" && e.type != "constant")
            fail(e.where, "emitter type '" + e.type + "' is not supported (area, envmap, constant)");
        if (scene_.envmap) fail(e.where, "only one environment emitter (envmap or constant) is supported");
        if (e.type == "constant") {
            auto image = std::make_shared<Image>(kConstantEnvWidth, kConstantEnvHeight,
                                                 colorProperty(e, "radiance", std::nullopt, false));
            e.warnUnused();
            scene_.envmap = std::make_shared<EnvironmentMap>(std::move(image), 1.0f, 0.0f);
            return;
        }
        const Property* filename = e.find("filename");
        if (!filename || filename->kind != Property::Kind::String)
            fail(e.where, e.describe() + " needs a <string name=\"filename\">");
        auto image = std::make_shared<Image>(readImage(mitsuba::resolveFile(document_, *filename)));
        const float scale = float(e.number("scale", 1.0));
        if (scale < 0.0f) fail(e.find("scale")->where, "scale must not be negative");
        const float rotate = envmapRotation(e.transform("to_world"), e);
        e.warnUnused();
        scene_.envmap = std::make_shared<EnvironmentMap>(std::move(image), scale, rotate);
    }

    // Mitsuba's lat-long map has u = 0 looking along −z; ours has the image centre there. Both put
    // the zenith (+y) at row 0 and turn u towards +x, so a map rotated by α about +y in Mitsuba is
    // ours with rotate = α + 180°. Other rotations cannot be expressed by our rotate.
    static float envmapRotation(const Mat4& toWorld, const Object& e) {
        const Mat3 r(toWorld);
        const Vec3 x = r[0], y = r[1], z = r[2];
        const bool aboutY = glm::length(y - Vec3(0, 1, 0)) < 1e-4f && std::abs(glm::length(x) - 1.0f) < 1e-4f &&
                            std::abs(glm::length(z) - 1.0f) < 1e-4f && std::abs(glm::dot(x, z)) < 1e-4f &&
                            std::abs(x.y) < 1e-4f && glm::determinant(r) > 0.0f;
        if (!aboutY) fail(e.where, "the envmap's to_world must be a rotation about +y (our maps turn about +y only)");
        return glm::degrees(std::atan2(-x.z, x.x)) + 180.0f;
    }

    std::filesystem::path path_;
    mitsuba::Document document_;
    std::optional<glm::ivec2> resolution_;  // --resolution, in place of every film size
    Scene scene_;
    std::map<const Object*, int> materials_;
    std::map<const Object*, std::shared_ptr<Image>> images_;
    std::set<std::string> shapeNames_, materialNames_;
    int defaultMaterial_ = -1;
};

}  // namespace

Scene loadMitsubaScene(const std::filesystem::path& path, const SceneLoadOptions& options) {
    return MitsubaLoader(path, options).load();
}

}  // namespace psdr
