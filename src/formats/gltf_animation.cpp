#include "formats/gltf_animation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "core/error.hpp"
#include "core/files.hpp"

namespace lasyn {
namespace {

static_assert(std::endian::native == std::endian::little, "glb files are little-endian");

using nlohmann::json;

constexpr std::uint32_t kGlbMagic = 0x46546C67;    // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;   // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;    // "BIN\0"
constexpr int kFloat = 5126, kUnsignedInt = 5125;  // accessor component types
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

// The BIN chunk and the buffer views and accessors that describe it, one view per accessor.
class BinaryBuilder {
 public:
  // `values` holds count x components floats; min and max per component when `bounded`.
  int add_floats(const std::vector<float>& values, int components, const char* type,
                 std::optional<int> target, bool bounded) {
    json accessor = view_of(values.data(), values.size() * sizeof(float), target);
    accessor["componentType"] = kFloat;
    accessor["count"] = values.size() / static_cast<std::size_t>(components);
    accessor["type"] = type;
    if (bounded) add_bounds(accessor, values, components);
    return add_accessor(std::move(accessor));
  }

  int add_indices(const std::vector<std::uint32_t>& indices) {
    json accessor =
        view_of(indices.data(), indices.size() * sizeof(std::uint32_t), kElementArrayBuffer);
    accessor["componentType"] = kUnsignedInt;
    accessor["count"] = indices.size();
    accessor["type"] = "SCALAR";
    return add_accessor(std::move(accessor));
  }

  const std::string& bytes() const { return bytes_; }
  json views() const { return views_; }
  json accessors() const { return accessors_; }

 private:
  json view_of(const void* data, std::size_t size, std::optional<int> target) {
    json view = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", size}};
    if (target) view["target"] = *target;
    bytes_.append(static_cast<const char*>(data), size);  // every element is 4 bytes: aligned
    views_.push_back(std::move(view));
    return json{{"bufferView", views_.size() - 1}};
  }

  static void add_bounds(json& accessor, const std::vector<float>& values, int components) {
    std::vector<float> low(components, std::numeric_limits<float>::infinity());
    std::vector<float> high(components, -std::numeric_limits<float>::infinity());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::size_t c = i % static_cast<std::size_t>(components);
      low[c] = std::min(low[c], values[i]);
      high[c] = std::max(high[c], values[i]);
    }
    accessor["min"] = low;
    accessor["max"] = high;
  }

  int add_accessor(json accessor) {
    accessors_.push_back(std::move(accessor));
    return static_cast<int>(accessors_.size() - 1);
  }

  std::string bytes_;
  json views_ = json::array(), accessors_ = json::array();
};

bool finite(const Eigen::Vector3f& v) { return v.allFinite(); }

void check_vertices(const std::vector<Eigen::Vector3f>& values, std::size_t vertices,
                    const std::string& what, const std::string& file) {
  if (values.size() != vertices) {
    throw Error(file, fmt::format("{}: {} values for {} vertices", what, values.size(), vertices));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!finite(values[i])) throw Error(file, fmt::format("{} {} is not finite", what, i));
  }
}

void check_mesh(const GltfMesh& mesh, const std::string& file) {
  const std::size_t vertices = mesh.positions.size();
  if (vertices == 0) throw Error(file, "the mesh has no vertices");
  if (vertices > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(file, fmt::format("{} vertices do not fit 32-bit indices", vertices));
  }
  check_vertices(mesh.positions, vertices, "position", file);
  if (mesh.triangles.empty()) throw Error(file, "the mesh has no triangles");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const std::uint32_t index : mesh.triangles[t]) {
      if (index >= vertices) {
        throw Error(file, fmt::format("triangle {} names vertex {} of {}", t, index, vertices));
      }
    }
  }
  if (!mesh.normals.empty()) check_vertices(mesh.normals, vertices, "normal", file);
  for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
    if (mesh.normals[i].norm() == 0.0f) throw Error(file, fmt::format("normal {} is zero", i));
  }
  if (!mesh.colours.empty()) check_vertices(mesh.colours, vertices, "colour", file);
  for (std::size_t i = 0; i < mesh.colours.size(); ++i) {
    if (mesh.colours[i].minCoeff() < 0.0f || mesh.colours[i].maxCoeff() > 1.0f) {
      throw Error(file, fmt::format("colour {} is outside 0..1", i));
    }
  }
}

void check_targets(const GltfAnimation& animation, const std::string& file) {
  std::set<std::string> names;
  for (const GltfMorphTarget& target : animation.targets) {
    if (target.name.empty()) throw Error(file, "a morph target has no name");
    if (!names.insert(target.name).second) {
      throw Error(file, fmt::format("morph target '{}' twice", target.name));
    }
    check_vertices(target.position_deltas, animation.mesh.positions.size(),
                   fmt::format("morph target '{}' delta", target.name), file);
  }
}

void check_frames(const GltfAnimation& animation, const std::string& file) {
  if (animation.frames.empty()) throw Error(file, "no frames");
  for (std::size_t f = 0; f < animation.frames.size(); ++f) {
    const GltfPoseFrame& frame = animation.frames[f];
    if (frame.weights.size() != animation.targets.size()) {
      throw Error(file, fmt::format("frame {}: {} weights for {} morph targets", f,
                                    frame.weights.size(), animation.targets.size()));
    }
    if (!std::all_of(frame.weights.begin(), frame.weights.end(),
                     [](float w) { return std::isfinite(w); })) {
      throw Error(file, fmt::format("frame {}: a weight is not finite", f));
    }
    if (!frame.rotation.coeffs().allFinite() || frame.rotation.norm() == 0.0) {
      throw Error(file,
                  fmt::format("frame {}: the rotation is not a finite, non-zero quaternion", f));
    }
    if (!frame.translation.allFinite()) {
      throw Error(file, fmt::format("frame {}: the translation is not finite", f));
    }
  }
}

void check_animation(const GltfAnimation& animation, const std::string& file) {
  if (!(std::isfinite(animation.scale) && animation.scale > 0)) {
    throw Error(file, fmt::format("scale {} is not positive", animation.scale));
  }
  if (!(std::isfinite(animation.frame_rate) && animation.frame_rate > 0)) {
    throw Error(file, fmt::format("frame rate {} is not positive", animation.frame_rate));
  }
  if (!animation.pivot.allFinite()) throw Error(file, "the pivot is not finite");
  check_mesh(animation.mesh, file);
  check_targets(animation, file);
  check_frames(animation, file);
}

std::vector<float> flattened(const std::vector<Eigen::Vector3f>& values, float scale) {
  std::vector<float> flat;
  flat.reserve(values.size() * 3);
  for (const Eigen::Vector3f& v : values) {
    for (int c = 0; c < 3; ++c) flat.push_back(v[c] * scale);
  }
  return flat;
}

std::vector<float> unit_normals(const std::vector<Eigen::Vector3f>& normals) {
  std::vector<Eigen::Vector3f> unit;
  unit.reserve(normals.size());
  for (const Eigen::Vector3f& n : normals) unit.push_back(n.normalized());
  return flattened(unit, 1.0f);
}

std::vector<std::uint32_t> indices_of(const GltfMesh& mesh) {
  std::vector<std::uint32_t> indices;
  indices.reserve(mesh.triangles.size() * 3);
  for (const auto& triangle : mesh.triangles)
    indices.insert(indices.end(), triangle.begin(), triangle.end());
  return indices;
}

std::vector<float> as_floats(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

json primitive_of(const GltfAnimation& animation, BinaryBuilder& bin) {
  const GltfMesh& mesh = animation.mesh;
  const auto scale = static_cast<float>(animation.scale);
  json attributes = {{"POSITION", bin.add_floats(flattened(mesh.positions, scale), 3, "VEC3",
                                                 kArrayBuffer, true)}};
  if (!mesh.normals.empty()) {
    attributes["NORMAL"] =
        bin.add_floats(unit_normals(mesh.normals), 3, "VEC3", kArrayBuffer, false);
  }
  if (!mesh.colours.empty()) {
    attributes["COLOR_0"] =
        bin.add_floats(flattened(mesh.colours, 1.0f), 3, "VEC3", kArrayBuffer, false);
  }
  json primitive = {{"attributes", attributes},
                    {"indices", bin.add_indices(indices_of(mesh))},
                    {"mode", kTriangles}};
  json targets = json::array();
  for (const GltfMorphTarget& target : animation.targets) {
    targets.push_back({{"POSITION", bin.add_floats(flattened(target.position_deltas, scale), 3,
                                                   "VEC3", kArrayBuffer, true)}});
  }
  if (!targets.empty()) primitive["targets"] = targets;
  return primitive;
}

json mesh_of(const GltfAnimation& animation, BinaryBuilder& bin) {
  json mesh = {{"name", animation.mesh_name},
               {"primitives", json::array({primitive_of(animation, bin)})}};
  if (animation.targets.empty()) return mesh;
  json names = json::array();
  for (const GltfMorphTarget& target : animation.targets) names.push_back(target.name);
  mesh["weights"] = std::vector<float>(animation.targets.size(), 0.0f);
  mesh["extras"] = {{"targetNames", names}};
  return mesh;
}

// Unit quaternions, each on the hemisphere of the one before.
std::vector<float> rotations_of(const std::vector<GltfPoseFrame>& frames) {
  std::vector<float> values;
  values.reserve(frames.size() * 4);
  Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
  for (const GltfPoseFrame& frame : frames) {
    Eigen::Quaterniond q = frame.rotation.normalized();
    if (q.dot(previous) < 0) q.coeffs() = -q.coeffs();
    for (int c = 0; c < 4; ++c) values.push_back(static_cast<float>(q.coeffs()[c]));  // x y z w
    previous = q;
  }
  return values;
}

json animation_of(const GltfAnimation& animation, BinaryBuilder& bin) {
  const std::vector<GltfPoseFrame>& frames = animation.frames;
  std::vector<float> times, weights, translations;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    times.push_back(static_cast<float>(static_cast<double>(f) / animation.frame_rate));
    weights.insert(weights.end(), frames[f].weights.begin(), frames[f].weights.end());
    const Eigen::Vector3d at = animation.scale * (animation.pivot + frames[f].translation);
    const std::vector<float> xyz = as_floats(at);
    translations.insert(translations.end(), xyz.begin(), xyz.end());
  }
  const int input = bin.add_floats(times, 1, "SCALAR", std::nullopt, true);
  json samplers = json::array(), channels = json::array();
  const auto add_channel = [&](int output, int node, const char* path) {
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    channels.push_back(
        {{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
  };
  if (!animation.targets.empty()) {
    add_channel(bin.add_floats(weights, 1, "SCALAR", std::nullopt, false), 1, "weights");
  }
  add_channel(bin.add_floats(rotations_of(frames), 4, "VEC4", std::nullopt, false), 0, "rotation");
  add_channel(bin.add_floats(translations, 3, "VEC3", std::nullopt, false), 0, "translation");
  return {{"name", animation.animation_name}, {"samplers", samplers}, {"channels", channels}};
}

json nodes_of(const GltfAnimation& animation) {
  const Eigen::Vector3d pivot = animation.scale * animation.pivot;
  return json::array(
      {{{"name", "head"}, {"children", json::array({1})}, {"translation", as_floats(pivot)}},
       {{"name", animation.mesh_name}, {"mesh", 0}, {"translation", as_floats(-pivot)}}});
}

void append_u32(std::string& out, std::uint32_t value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

void append_chunk(std::string& out, std::uint32_t type, std::string data, char padding) {
  data.resize((data.size() + 3) / 4 * 4, padding);
  append_u32(out, static_cast<std::uint32_t>(data.size()));
  append_u32(out, type);
  out += data;
}

std::string glb_of(const json& document, const std::string& bin, const std::string& file) {
  const std::string text = document.dump();
  const std::uint64_t total = 12 + 8 + (text.size() + 3) / 4 * 4 + 8 + bin.size();
  if (total > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(file, fmt::format("{} bytes do not fit a glb file (4 GiB at most)", total));
  }
  std::string out;
  out.reserve(total);
  append_u32(out, kGlbMagic);
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(total));
  append_chunk(out, kJsonChunk, text, ' ');
  append_chunk(out, kBinChunk, bin, '\0');
  return out;
}

}  // namespace

std::string format_gltf_animation(const GltfAnimation& animation, const std::string& file) {
  check_animation(animation, file);
  BinaryBuilder bin;
  json document;
  document["asset"] = {{"version", "2.0"}, {"generator", "lasyn"}};
  document["scene"] = 0;
  document["scenes"] = json::array({{{"nodes", json::array({0})}}});
  document["nodes"] = nodes_of(animation);
  document["meshes"] = json::array({mesh_of(animation, bin)});
  document["animations"] = json::array({animation_of(animation, bin)});
  document["buffers"] = json::array({{{"byteLength", bin.bytes().size()}}});
  document["bufferViews"] = bin.views();
  document["accessors"] = bin.accessors();
  return glb_of(document, bin.bytes(), file);
}

void write_gltf_animation(const std::filesystem::path& path, const GltfAnimation& animation) {
  write_file(path, format_gltf_animation(animation, path.string()));
}

}  // namespace lasyn
