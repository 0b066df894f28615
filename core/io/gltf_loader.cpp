#include <psdr/core/io/gltf_loader.h>

// tinygltf is compiled here, without stb_image: Debian's libtinygltf decodes images with stb_image,
// which read past the buffer of a GLB whose image bufferView ends beyond it (fuzz_gltf, see
// docs/robustness.md). Images are kept encoded and decoded by OpenImageIO (decodeImage), only
// when a material uses them.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <psdr/core/error.h>
#include <psdr/core/image.h>
#include <psdr/core/input_file.h>

namespace psdr {
namespace {

using DMat4 = glm::dmat4;

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// tinygltf's image callback decodes nothing. With `keep` (a bool*) set, an image given by a uri
// (data: or a file) keeps its encoded bytes in Image::image for linearImage. An image in a
// bufferView keeps none: tinygltf passes its bytes without checking the bufferView against its
// buffer, so they are taken from the buffer once bufferViewBytes has checked it.
bool keepEncodedImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void* keep) {
    if (*static_cast<const bool*>(keep) && image->bufferView < 0 && bytes && size > 0)
        image->image.assign(bytes, bytes + size);
    return true;
}

// tinygltf's file callbacks, so that the buffers and images a glTF names are read as every input
// is (its own FileExists opens the file, which waits forever on a FIFO).
bool inputFileExists(const std::string& path, void*) { return fileExists(path); }

bool readGltfResource(std::vector<unsigned char>* out, std::string* error, const std::string& path, void*) {
    try {
        const std::string bytes = readInputFile(path);
        out->assign(bytes.begin(), bytes.end());
        return true;
    } catch (const Error& e) {
        *error = e.what();
        return false;
    }
}

// The deepest nesting of arrays and objects in JSON text (strings skipped). tinygltf converts
// extras and extensions by recursion, so a deep one would overflow the stack.
size_t jsonNesting(std::string_view text) {
    size_t depth = 0, deepest = 0;
    bool inString = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return deepest;
}

// Parses the file; images stay encoded (their bytes kept only when the caller will decode them).
tinygltf::Model loadModel(const std::filesystem::path& path, bool keepImages) {
    const std::string file = path.string();
    const std::string bytes = readInputFile(path);
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(keepEncodedImage, &keepImages);
    gltf.SetFsCallbacks(
        {inputFileExists, tinygltf::ExpandFilePath, readGltfResource, tinygltf::WriteWholeFile, nullptr});
    tinygltf::Model model;
    std::string error, warning;
    const bool binary = lowerExtension(path) == ".glb";
    const std::string directory = path.parent_path().string();
    // A GLB's JSON chunk starts at byte 20, its length at byte 12 (little-endian).
    std::string_view json = bytes;
    if (binary && bytes.size() >= 20) {
        const auto at = [&](size_t i) { return uint32_t(uint8_t(bytes[i])); };
        const size_t length = at(12) | at(13) << 8 | at(14) << 16 | at(15) << 24;
        json = std::string_view(bytes).substr(20, length);
    }
    constexpr size_t kMaxNesting = 100;
    if (jsonNesting(json) > kMaxNesting)
        fail(file, "", "JSON arrays and objects nest more than " + std::to_string(kMaxNesting) + " deep");
    const bool ok =
        binary
            ? gltf.LoadBinaryFromMemory(&model, &error, &warning, reinterpret_cast<const unsigned char*>(bytes.data()),
                                        unsigned(bytes.size()), directory)
            : gltf.LoadASCIIFromString(&model, &error, &warning, bytes.data(), unsigned(bytes.size()), directory);
    if (!ok) {
        // tinygltf's messages can span lines; the contract wants one.
        std::replace(error.begin(), error.end(), '\n', ' ');
        while (!error.empty() && error.back() == ' ') error.pop_back();
        fail(file, "", "not a readable glTF 2.0 file: " + (error.empty() ? std::string("unknown error") : error));
    }
    return model;
}

// ---- accessors ---------------------------------------------------------------------------------

// Typed view of an accessor's elements inside its buffer, validated against the buffer's size.
struct AccessorView {
    const unsigned char* data = nullptr;
    size_t stride = 0, count = 0;
    int componentType = 0, components = 0;
    bool normalized = false;
};

// The bytes of a bufferView, checked against its buffer (tinygltf does not check); errors name `field`.
std::span<const unsigned char> bufferViewBytes(const tinygltf::Model& model, int index, const std::string& file,
                                               const std::string& field) {
    if (index < 0 || size_t(index) >= model.bufferViews.size()) fail(file, field, "bufferView does not exist");
    const tinygltf::BufferView& view = model.bufferViews[index];
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
        fail(file, field, "bufferView refers to a missing buffer");
    const std::vector<unsigned char>& buffer = model.buffers[view.buffer].data;
    if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
        fail(file, field, "bufferView extends past the end of its buffer");
    return {buffer.data() + view.byteOffset, view.byteLength};
}

AccessorView viewAccessor(const tinygltf::Model& model, int index, const std::string& file) {
    const std::string field = "accessors[" + std::to_string(index) + "]";
    if (index < 0 || size_t(index) >= model.accessors.size()) fail(file, field, "accessor does not exist");
    const tinygltf::Accessor& accessor = model.accessors[index];
    if (accessor.sparse.isSparse) fail(file, field, "sparse accessors are not supported");
    if (accessor.bufferView < 0 || size_t(accessor.bufferView) >= model.bufferViews.size())
        fail(file, field, "accessor has no valid bufferView");
    const tinygltf::BufferView& bufferView = model.bufferViews[accessor.bufferView];
    const std::span<const unsigned char> bytes = bufferViewBytes(model, accessor.bufferView, file, field);

    AccessorView view;
    view.count = accessor.count;
    view.componentType = accessor.componentType;
    view.components = tinygltf::GetNumComponentsInType(uint32_t(accessor.type));
    view.normalized = accessor.normalized;
    const int componentSize = tinygltf::GetComponentSizeInBytes(uint32_t(accessor.componentType));
    // ByteStride() treats a byteStride of 0 (old exporters) as tightly packed.
    const int stride = accessor.ByteStride(bufferView);
    if (componentSize <= 0 || view.components <= 0 || stride <= 0) fail(file, field, "invalid type or byteStride");
    view.stride = size_t(stride);

    // The last element must end inside the bufferView (in this order, nothing can overflow).
    const size_t elementSize = size_t(componentSize) * size_t(view.components);
    if (view.count > 0 && (accessor.byteOffset > bytes.size() || elementSize > bytes.size() - accessor.byteOffset ||
                           view.count - 1 > (bytes.size() - accessor.byteOffset - elementSize) / view.stride))
        fail(file, field, "accessor extends past the end of its bufferView");
    view.data = bytes.data() + accessor.byteOffset;
    return view;
}

template <typename T>
T load(const unsigned char* p) {
    T value;
    std::memcpy(&value, p, sizeof(T));
    return value;
}

// Component c of element i as a float. Integer components are mapped to [0,1] or [-1,1] when
// normalised (the accessor says so, or the attribute requires it: texture coordinates).
float component(const AccessorView& view, size_t i, int c, bool normalize) {
    const unsigned char* p = view.data + i * view.stride;
    normalize = normalize || view.normalized;
    switch (view.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return load<float>(p + 4 * c);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            const float v = float(load<uint8_t>(p + c));
            return normalize ? v / 255.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            const float v = float(load<uint16_t>(p + 2 * c));
            return normalize ? v / 65535.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const float v = float(load<int8_t>(p + c));
            return normalize ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            const float v = float(load<int16_t>(p + 2 * c));
            return normalize ? std::max(v / 32767.0f, -1.0f) : v;
        }
        default:
            return std::nanf("");  // rejected by the callers' finiteness checks
    }
}

template <int N>
std::vector<glm::vec<N, float>> readVectors(const tinygltf::Model& model, int index, bool normalize,
                                            const std::string& file, const std::string& attribute) {
    const AccessorView view = viewAccessor(model, index, file);
    const std::string field = "accessors[" + std::to_string(index) + "]";
    if (view.components != N) fail(file, field, attribute + " must have " + std::to_string(N) + " components");
    if (view.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ||
        view.componentType == TINYGLTF_COMPONENT_TYPE_INT || view.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
        fail(file, field, attribute + " has an unsupported component type");
    std::vector<glm::vec<N, float>> values(view.count);
    for (size_t i = 0; i < view.count; ++i)
        for (int c = 0; c < N; ++c) {
            values[i][c] = component(view, i, c, normalize);
            if (!std::isfinite(values[i][c]))
                fail(file, field, attribute + " element " + std::to_string(i) + " is not finite");
        }
    return values;
}

std::vector<uint32_t> readIndices(const tinygltf::Model& model, int index, size_t vertexCount,
                                  const std::string& file) {
    const AccessorView view = viewAccessor(model, index, file);
    const std::string field = "accessors[" + std::to_string(index) + "]";
    if (view.components != 1) fail(file, field, "indices must be scalars");
    std::vector<uint32_t> indices(view.count);
    for (size_t i = 0; i < view.count; ++i) {
        const unsigned char* p = view.data + i * view.stride;
        switch (view.componentType) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                indices[i] = load<uint8_t>(p);
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
                indices[i] = load<uint16_t>(p);
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
                indices[i] = load<uint32_t>(p);
                break;
            default:
                fail(file, field, "indices must be unsigned byte, short or int");
        }
        if (indices[i] >= vertexCount)
            fail(
                file, field,
                "index " + std::to_string(indices[i]) + " out of range (" + std::to_string(vertexCount) + " vertices)");
    }
    return indices;
}

// ---- node hierarchy ------------------------------------------------------------------------------

DMat4 localTransform(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());  // column-major, as GLM
    DMat4 m(1.0);
    if (node.translation.size() == 3)
        m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4)  // glTF stores (x, y, z, w)
        m = m * glm::mat4_cast(
                    glm::normalize(glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2])));
    if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

struct NodeInstance {
    int node;
    DMat4 toWorld;
};

// Nodes of the default scene, depth first in file order, with accumulated transforms. A file
// without scenes shows every root node (glTF leaves that case to the application).
std::vector<NodeInstance> sceneNodes(const tinygltf::Model& model, const std::string& file) {
    std::vector<int> roots;
    if (!model.scenes.empty()) {
        const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
        if (size_t(scene) >= model.scenes.size()) fail(file, "scene", "default scene does not exist");
        roots = model.scenes[scene].nodes;
    } else {
        std::vector<bool> isChild(model.nodes.size(), false);
        for (const tinygltf::Node& node : model.nodes)
            for (int child : node.children)
                if (child >= 0 && size_t(child) < isChild.size()) isChild[child] = true;
        for (size_t n = 0; n < model.nodes.size(); ++n)
            if (!isChild[n]) roots.push_back(int(n));
    }

    // An explicit stack, not recursion: a chain of nodes is as deep as the file is long. glTF nodes
    // form trees, so a node reached twice closes a cycle or has a second parent; either is refused
    // (a second parent could also multiply the instances exponentially).
    std::vector<NodeInstance> instances;
    std::vector<bool> reached(model.nodes.size(), false);
    std::vector<NodeInstance> pending;  // node and its parent's transform, last to visit first
    for (auto root = roots.rbegin(); root != roots.rend(); ++root) pending.push_back({*root, DMat4(1.0)});
    while (!pending.empty()) {
        const NodeInstance next = pending.back();
        pending.pop_back();
        const int n = next.node;
        if (n < 0 || size_t(n) >= model.nodes.size())
            fail(file, "nodes", "node " + std::to_string(n) + " does not exist");
        if (reached[n])
            fail(file, "nodes[" + std::to_string(n) + "]",
                 "node is reached twice: the hierarchy has a cycle or a node with two parents");
        reached[n] = true;
        const DMat4 toWorld = next.toWorld * localTransform(model.nodes[n]);
        instances.push_back({n, toWorld});
        const std::vector<int>& children = model.nodes[n].children;
        for (auto child = children.rbegin(); child != children.rend(); ++child) pending.push_back({*child, toWorld});
    }
    return instances;
}

// ---- primitives ----------------------------------------------------------------------------------

// Joins vertices with exactly equal positions. glTF splits vertices wherever any attribute
// differs; our attributes live on corners, so joining restores the surface's real connectivity
// (shared edges are what silhouette and boundary sampling look for).
void weldEqualPositions(TriangleMesh& mesh) {
    struct Hash {
        size_t operator()(const Vec3& p) const {
            uint32_t bits[3];
            std::memcpy(bits, &p, sizeof(bits));
            return (size_t(bits[0]) * 73856093u) ^ (size_t(bits[1]) * 19349663u) ^ (size_t(bits[2]) * 83492791u);
        }
    };
    std::unordered_map<Vec3, uint32_t, Hash> firstIndex;
    std::vector<uint32_t> remap(mesh.objectPositions.size());
    std::vector<Vec3> welded;
    for (size_t v = 0; v < mesh.objectPositions.size(); ++v) {
        const Vec3 p = mesh.objectPositions[v] + Vec3(0.0f);  // -0 and +0 hash alike
        const auto [it, inserted] = firstIndex.try_emplace(p, uint32_t(welded.size()));
        if (inserted) welded.push_back(p);
        remap[v] = it->second;
    }
    for (glm::uvec3& t : mesh.triangles) t = glm::uvec3(remap[t.x], remap[t.y], remap[t.z]);
    mesh.objectPositions = std::move(welded);
}

// Unit geometric normal of a triangle (+z for a degenerate one).
Vec3 unitNormal(const std::vector<Vec3>& positions, const glm::uvec3& t) {
    const Vec3 g = glm::cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]);
    const float length = glm::length(g);
    return length > 0.0f ? g / length : Vec3(0.0f, 0.0f, 1.0f);
}

// One TRIANGLES primitive in world space (the node transform baked in). `uvSet` names the
// TEXCOORD_n that becomes the corner uvs. Returns false for other primitive modes.
bool readTrianglePrimitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive, const DMat4& toWorld,
                           int uvSet, const std::string& file, const std::string& field, TriangleMesh& mesh) {
    if (primitive.mode != TINYGLTF_MODE_TRIANGLES && primitive.mode != -1) return false;  // -1: mode absent
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) fail(file, field, "primitive has no POSITION attribute");
    const std::vector<Vec3> positions = readVectors<3>(model, position->second, false, file, "POSITION");

    std::vector<uint32_t> indices;
    if (primitive.indices >= 0) {
        indices = readIndices(model, primitive.indices, positions.size(), file);
    } else {
        indices.resize(positions.size());
        for (size_t i = 0; i < indices.size(); ++i) indices[i] = uint32_t(i);
    }
    if (indices.size() % 3 != 0) fail(file, field, "index count is not a multiple of 3");

    std::vector<Vec2> uvs;
    const auto uv = primitive.attributes.find("TEXCOORD_" + std::to_string(uvSet));
    if (uv != primitive.attributes.end()) uvs = readVectors<2>(model, uv->second, true, file, uv->first);
    std::vector<Vec3> normals;
    const auto normal = primitive.attributes.find("NORMAL");
    if (normal != primitive.attributes.end()) normals = readVectors<3>(model, normal->second, false, file, "NORMAL");
    if ((!uvs.empty() && uvs.size() != positions.size()) || (!normals.empty() && normals.size() != positions.size()))
        fail(file, field, "attribute counts differ from the POSITION count");

    const Mat4 m(toWorld);
    const Mat3 normalMatrix = glm::transpose(glm::inverse(Mat3(m)));
    // A mirroring transform turns counter-clockwise (front) faces clockwise: swap two corners back.
    const bool mirrored = glm::determinant(Mat3(m)) < 0.0f;

    mesh = TriangleMesh();
    mesh.objectPositions.reserve(positions.size());
    for (const Vec3& p : positions) mesh.objectPositions.push_back(Vec3(m * Vec4(p, 1.0f)));
    checkWorldPositions(mesh.objectPositions, file, field);
    for (size_t t = 0; t < indices.size(); t += 3) {
        const uint32_t corner[3] = {indices[t], indices[t + (mirrored ? 2 : 1)], indices[t + (mirrored ? 1 : 2)]};
        mesh.triangles.push_back({corner[0], corner[1], corner[2]});
        for (uint32_t v : corner) {
            if (!uvs.empty()) mesh.cornerUVs.push_back(uvs[v]);  // glTF's uv origin is the image's top-left, as ours
            if (!normals.empty()) {
                const Vec3 n = normalMatrix * normals[v];
                const float length = glm::length(n);
                mesh.cornerNormals.push_back(length > 0.0f ? n / length : n);
            }
        }
    }
    // Corners whose normal was zero take their triangle's geometric normal.
    for (size_t c = 0; c < mesh.cornerNormals.size(); ++c)
        if (mesh.cornerNormals[c] == Vec3(0.0f))
            mesh.cornerNormals[c] = unitNormal(mesh.objectPositions, mesh.triangles[c / 3]);
    weldEqualPositions(mesh);
    return true;
}

// ---- materials -----------------------------------------------------------------------------------

// A texture's image, decoded by OpenImageIO as linear RGB (colour images are sRGB-encoded; alpha
// is dropped). Its bytes are its bufferView's or, for a uri, those keepEncodedImage kept.
std::shared_ptr<Image> linearImage(const tinygltf::Model& model, int textureIndex, const std::string& file,
                                   const std::string& field) {
    if (textureIndex < 0 || size_t(textureIndex) >= model.textures.size()) fail(file, field, "texture does not exist");
    const int source = model.textures[textureIndex].source;
    if (source < 0 || size_t(source) >= model.images.size()) fail(file, field, "texture has no PNG/JPEG image source");
    const tinygltf::Image& src = model.images[source];
    const std::string imageField = "images[" + std::to_string(source) + "]";
    std::span<const unsigned char> encoded = src.image;
    if (src.bufferView >= 0) encoded = bufferViewBytes(model, src.bufferView, file, imageField + ".bufferView");
    else if (encoded.empty())
        fail(file, imageField,
             src.uri.rfind("data:", 0) == 0 || src.uri.empty() ? "image has no data"
                                                               : "image file '" + src.uri + "' could not be read");
    return std::make_shared<Image>(decodeImage(encoded, file, imageField));
}

Color toColor(const std::vector<double>& v, Color fallback) {
    return v.size() >= 3 ? Color(float(v[0]), float(v[1]), float(v[2])) : fallback;
}

// Materials are shared by primitives and images by textures: decode each once.
class MaterialTable {
public:
    MaterialTable(const tinygltf::Model& model, const std::string& file) : model_(model), file_(file) {}

    // pbrMetallicRoughness.baseColorFactor × baseColorTexture, the factor baked into the texels.
    Texture albedo(int m) {
        const tinygltf::PbrMetallicRoughness& pbr = model_.materials[m].pbrMetallicRoughness;
        const Color factor = toColor(pbr.baseColorFactor, Color(1.0f));
        if (pbr.baseColorTexture.index < 0) return Texture(factor);
        std::shared_ptr<Image> image = decoded(
            pbr.baseColorTexture.index, "materials[" + std::to_string(m) + "].pbrMetallicRoughness.baseColorTexture");
        if (factor != Color(1.0f)) {
            image = std::make_shared<Image>(*image);
            for (Color& texel : image->pixels()) texel *= factor;
        }
        return Texture(image);
    }

    // emissiveFactor × KHR_materials_emissive_strength × mean of emissiveTexture. The texture mean
    // is an approximation: our area emitters have one radiance per shape, not a texture.
    Color emission(int m) {
        const tinygltf::Material& material = model_.materials[m];
        Color radiance = toColor(material.emissiveFactor, Color(0.0f));
        const auto strength = material.extensions.find("KHR_materials_emissive_strength");
        if (strength != material.extensions.end() && strength->second.Has("emissiveStrength"))
            radiance *= float(strength->second.Get("emissiveStrength").GetNumberAsDouble());
        if (radiance != Color(0.0f) && material.emissiveTexture.index >= 0)
            radiance *=
                decoded(material.emissiveTexture.index, "materials[" + std::to_string(m) + "].emissiveTexture")->mean();
        if (!isFinite(radiance) || radiance.x < 0.0f || radiance.y < 0.0f || radiance.z < 0.0f)
            fail(file_, "materials[" + std::to_string(m) + "]", "emission must be finite and non-negative");
        return radiance;
    }

private:
    std::shared_ptr<Image> decoded(int texture, const std::string& field) {
        auto it = images_.find(texture);
        if (it == images_.end()) it = images_.emplace(texture, linearImage(model_, texture, file_, field)).first;
        return it->second;
    }

    const tinygltf::Model& model_;
    const std::string& file_;
    std::map<int, std::shared_ptr<Image>> images_;
};

// Names are how parameters and error messages refer to shapes and materials, so keep them unique.
std::string uniqueName(std::string name, std::set<std::string>& taken) {
    if (taken.insert(name).second) return name;
    for (int k = 2;; ++k)
        if (taken.insert(name + "_" + std::to_string(k)).second) return name + "_" + std::to_string(k);
}

}  // namespace

Scene loadGltfScene(const std::filesystem::path& path, const GltfLoadOptions& options) {
    const std::string file = path.string();
    if (options.height <= 0) fail(file, "height", "film height must be positive");
    const tinygltf::Model model = loadModel(path, true);
    MaterialTable table(model, file);

    Scene scene;
    scene.source = file;
    std::set<std::string> materialNames, shapeNames;
    for (size_t m = 0; m < model.materials.size(); ++m) {
        const std::string& name = model.materials[m].name;
        scene.materials.push_back(
            {uniqueName(name.empty() ? "material" + std::to_string(m) : name, materialNames), table.albedo(int(m))});
    }
    std::vector<std::optional<Color>> emission(model.materials.size());
    int defaultMaterial = -1;

    bool haveCamera = false;
    for (const NodeInstance& instance : sceneNodes(model, file)) {
        const tinygltf::Node& node = model.nodes[instance.node];
        if (!haveCamera && node.camera >= 0 && size_t(node.camera) < model.cameras.size() &&
            model.cameras[node.camera].type == "perspective") {
            const tinygltf::PerspectiveCamera& camera = model.cameras[node.camera].perspective;
            if (!(camera.yfov > 0.0 && camera.yfov < glm::pi<double>()))
                fail(file, "cameras[" + std::to_string(node.camera) + "].perspective.yfov", "must be in (0, pi)");
            // aspectRatio is optional in glTF (the viewport decides); without it the film is square.
            const double aspect = camera.aspectRatio > 0.0 ? camera.aspectRatio : 1.0;
            const Mat4 m(instance.toWorld);
            const float determinant = glm::determinant(Mat3(m));
            if (determinant == 0.0f || !std::isfinite(determinant))
                fail(file, "nodes[" + std::to_string(instance.node) + "]", "the camera's transform is singular");
            const Vec3 eye(m * Vec4(0, 0, 0, 1));
            // A glTF camera looks down its local -Z with +Y up.
            const Vec3 forward = glm::normalize(Vec3(m * Vec4(0, 0, -1, 0)));
            const Vec3 up(m * Vec4(0, 1, 0, 0));
            const int width = std::max(1, int(std::lround(options.height * aspect)));
            scene.cameras.emplace_back(eye, eye + forward, up, float(glm::degrees(camera.yfov)), width, options.height);
            haveCamera = true;
        }
        if (node.mesh < 0) continue;
        if (size_t(node.mesh) >= model.meshes.size())
            fail(file, "nodes[" + std::to_string(instance.node) + "].mesh", "mesh does not exist");
        const tinygltf::Mesh& gltfMesh = model.meshes[node.mesh];
        for (size_t p = 0; p < gltfMesh.primitives.size(); ++p) {
            const tinygltf::Primitive& primitive = gltfMesh.primitives[p];
            const std::string field = "meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) + "]";
            const int material = primitive.material;
            if (material >= int(model.materials.size())) fail(file, field + ".material", "material does not exist");
            // The uv set the base colour texture reads; TEXCOORD_0 otherwise.
            const int uvSet =
                material >= 0 ? model.materials[material].pbrMetallicRoughness.baseColorTexture.texCoord : 0;

            Shape shape;
            if (!readTrianglePrimitive(model, primitive, instance.toWorld, uvSet, file, field, shape.mesh)) continue;
            if (shape.mesh.triangles.empty()) continue;
            shape.name = uniqueName(
                (gltfMesh.name.empty() ? std::to_string(node.mesh) : gltfMesh.name) + "_" + std::to_string(p),
                shapeNames);
            if (material >= 0) {
                shape.material = material;
                if (!emission[material]) emission[material] = table.emission(material);
                if (*emission[material] != Color(0.0f)) {
                    shape.emitter = int(scene.emitters.size());
                    scene.emitters.push_back(AreaEmitter{*emission[material], 0.0f, int(scene.shapes.size())});
                }
            } else {
                // glTF's default material is white; 0.8 grey keeps energy below one bounce's worth.
                if (defaultMaterial < 0) {
                    defaultMaterial = int(scene.materials.size());
                    scene.materials.push_back({uniqueName("default", materialNames), Texture(Color(0.8f))});
                }
                shape.material = defaultMaterial;
            }
            scene.shapes.push_back(std::move(shape));
        }
    }
    if (scene.shapes.empty()) fail(file, "meshes", "the default scene has no triangle primitives");

    if (!haveCamera) {
        // Mesh-only assets still render: look at the bounding sphere from the +z side, framed
        // to fit a 40 degree square view.
        Bounds bounds;
        for (const Shape& shape : scene.shapes)
            for (const Vec3& p : shape.mesh.objectPositions) bounds.extend(p);
        const float fov = 40.0f;
        const float radius = bounds.radius() > 0.0f ? bounds.radius() : 1.0f;
        const float distance = radius / std::sin(glm::radians(0.5f * fov));
        const Vec3 target = bounds.centre();
        scene.cameras.emplace_back(target + Vec3(0.0f, 0.0f, distance), target, Vec3(0.0f, 1.0f, 0.0f), fov,
                                   options.height, options.height);
    }
    scene.finalize();
    return scene;
}

TriangleMesh readGltfMesh(const std::filesystem::path& path) {
    const std::string file = path.string();
    const tinygltf::Model model = loadModel(path, false);

    std::vector<TriangleMesh> parts;
    for (const NodeInstance& instance : sceneNodes(model, file)) {
        const int meshIndex = model.nodes[instance.node].mesh;
        if (meshIndex < 0) continue;
        if (size_t(meshIndex) >= model.meshes.size())
            fail(file, "nodes[" + std::to_string(instance.node) + "].mesh", "mesh does not exist");
        const tinygltf::Mesh& gltfMesh = model.meshes[meshIndex];
        for (size_t p = 0; p < gltfMesh.primitives.size(); ++p) {
            const std::string field = "meshes[" + std::to_string(meshIndex) + "].primitives[" + std::to_string(p) + "]";
            TriangleMesh part;
            if (readTrianglePrimitive(model, gltfMesh.primitives[p], instance.toWorld, 0, file, field, part))
                parts.push_back(std::move(part));
        }
    }

    // Corner attributes are all or nothing per mesh: parts without them get (0,0) uvs and their
    // geometric normals.
    const bool anyUVs =
        std::any_of(parts.begin(), parts.end(), [](const TriangleMesh& m) { return !m.cornerUVs.empty(); });
    const bool anyNormals =
        std::any_of(parts.begin(), parts.end(), [](const TriangleMesh& m) { return !m.cornerNormals.empty(); });
    TriangleMesh merged;
    for (TriangleMesh& part : parts) {
        if (anyUVs && part.cornerUVs.empty()) part.cornerUVs.assign(3 * part.triangleCount(), Vec2(0.0f));
        if (anyNormals && part.cornerNormals.empty())
            for (const glm::uvec3& t : part.triangles)
                part.cornerNormals.insert(part.cornerNormals.end(), 3, unitNormal(part.objectPositions, t));
        const uint32_t offset = uint32_t(merged.objectPositions.size());
        merged.objectPositions.insert(merged.objectPositions.end(), part.objectPositions.begin(),
                                      part.objectPositions.end());
        for (const glm::uvec3& t : part.triangles) merged.triangles.push_back(t + glm::uvec3(offset));
        merged.cornerUVs.insert(merged.cornerUVs.end(), part.cornerUVs.begin(), part.cornerUVs.end());
        merged.cornerNormals.insert(merged.cornerNormals.end(), part.cornerNormals.begin(), part.cornerNormals.end());
    }
    if (merged.triangles.empty()) fail(file, "meshes", "the default scene has no triangle primitives");
    weldEqualPositions(merged);
    return merged;
}

}  // namespace psdr
