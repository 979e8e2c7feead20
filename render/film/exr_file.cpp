#include "render/film/exr_file.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <fmt/format.h>
#include <half.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "render/film/one_line.hpp"

namespace lasyn {
namespace {

using film_detail::one_line;

namespace fs = std::filesystem;

constexpr float kHalfMax = 65504.0f;

std::string pixel_text(const FrameBuffers& frame, std::size_t i) {
  return fmt::format("({}, {})", i % frame.width, i / frame.width);
}

void check_frame(const fs::path& path, const FrameBuffers& frame) {
  if (frame.width <= 0 || frame.height <= 0) {
    throw Error(path.string(),
                fmt::format("cannot write an empty {}x{} frame", frame.width, frame.height));
  }
  const std::size_t n = frame.pixels();
  const std::array<std::pair<const char*, std::size_t>, 5> sizes{{{"beauty", frame.beauty.size()},
                                                                  {"albedo", frame.albedo.size()},
                                                                  {"normal", frame.normal.size()},
                                                                  {"depth", frame.depth.size()},
                                                                  {"region", frame.region.size()}}};
  for (const auto& [name, size] : sizes) {
    if (size != n) {
      throw Error(path.string(),
                  fmt::format("{} buffer holds {} pixels, the frame {}", name, size, n));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!frame.beauty[i].allFinite() || !frame.albedo[i].allFinite() ||
        !frame.normal[i].allFinite()) {
      throw Error(path.string(), "pixel " + pixel_text(frame, i) + " is not finite");
    }
    const float z = frame.depth[i];
    if (!(z > 0)) {
      throw Error(path.string(),
                  fmt::format("depth at pixel {} is {:f}, not positive", pixel_text(frame, i), z));
    }
  }
}

// The frame as one plane per EXR channel, in the file's types.
struct Planes {
  std::array<std::vector<half>, 9> colour;  // R G B, albedo.R G B, N.X Y Z
  std::vector<float> depth, region;
};

Planes planes_of(const FrameBuffers& frame) {
  const std::size_t n = frame.pixels();
  Planes p;
  for (auto& plane : p.colour) plane.resize(n);
  p.depth.resize(n);
  p.region.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::array<const Eigen::Vector3f*, 3> sources{&frame.beauty[i], &frame.albedo[i],
                                                        &frame.normal[i]};
    for (int s = 0; s < 3; ++s) {
      for (int c = 0; c < 3; ++c) {
        p.colour[3 * s + c][i] = half(std::clamp((*sources[s])[c], -kHalfMax, kHalfMax));
      }
    }
    p.depth[i] = std::isinf(frame.depth[i]) ? kExrBackgroundDepth : frame.depth[i];
    p.region[i] = frame.region[i];
  }
  return p;
}

template <typename T>
Imf::Slice slice_of(Imf::PixelType type, std::vector<T>& plane, int width) {
  return Imf::Slice(type, reinterpret_cast<char*>(plane.data()), sizeof(T), sizeof(T) * width);
}

void write_exr_file(const fs::path& temporary, const FrameBuffers& frame) {
  static const std::array<const char*, 9> colour_names{
      "R", "G", "B", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y", "N.Z"};
  Planes planes = planes_of(frame);
  Imf::Header header(frame.width, frame.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  Imf::FrameBuffer buffer;
  for (std::size_t k = 0; k < colour_names.size(); ++k) {
    header.channels().insert(colour_names[k], Imf::Channel(Imf::HALF));
    buffer.insert(colour_names[k], slice_of(Imf::HALF, planes.colour[k], frame.width));
  }
  header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
  buffer.insert("Z", slice_of(Imf::FLOAT, planes.depth, frame.width));
  header.channels().insert("region", Imf::Channel(Imf::FLOAT));
  buffer.insert("region", slice_of(Imf::FLOAT, planes.region, frame.width));
  Imf::OutputFile file(temporary.c_str(), header);
  file.setFrameBuffer(buffer);
  file.writePixels(frame.height);
}

}  // namespace

void write_exr(const fs::path& path, const FrameBuffers& frame) {
  check_frame(path, frame);
  try {
    write_atomically(path, [&](const fs::path& temporary) { write_exr_file(temporary, frame); });
  } catch (const Error&) {
    throw;
  } catch (const fs::filesystem_error& e) {
    throw Error(path.string(), e.code().message());
  } catch (const std::exception& e) {
    // OpenEXR's exceptions (Iex) and the filesystem's name the temporary file or nothing.
    throw Error(path.string(), one_line(e.what()));
  }
}

}  // namespace lasyn
