#include "render/film/png_file.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "render/film/one_line.hpp"

namespace lasyn {
namespace {

using film_detail::one_line;

namespace fs = std::filesystem;

void check_image(const fs::path& path, const Image8& image) {
  if (image.width <= 0 || image.height <= 0) {
    throw Error(path.string(),
                fmt::format("cannot write an empty {}x{} image", image.width, image.height));
  }
  if (image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height) {
    throw Error(path.string(), fmt::format("a {}x{} image holds {} bytes", image.width,
                                           image.height, image.rgb.size()));
  }
}

void write_png_file(const fs::path& path, const fs::path& temporary, const Image8& image) {
  // The temporary name does not end in .png, so the format is named, not guessed.
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw Error(path.string(), one_line(OIIO::geterror()));
  const OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(temporary.string(), spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, image.rgb.data()) || !out->close()) {
    throw Error(path.string(), one_line(out->geterror()));
  }
}

}  // namespace

void write_png(const fs::path& path, const Image8& image) {
  check_image(path, image);
  try {
    write_atomically(path,
                     [&](const fs::path& temporary) { write_png_file(path, temporary, image); });
  } catch (const fs::filesystem_error& e) {
    throw Error(path.string(), one_line(e.code().message()));
  }
}

std::string encode_png(const Image8& image, const std::string& what) {
  check_image(what, image);
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw Error(what, one_line(OIIO::geterror()));
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  if (!out->set_ioproxy(&proxy) || !out->open("in-memory.png", spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, image.rgb.data()) || !out->close()) {
    throw Error(what, one_line(out->geterror()));
  }
  return {bytes.begin(), bytes.end()};
}

Image8 read_png(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw Error(path.string(), one_line(OIIO::geterror()));
  if (std::string(in->format_name()) != "png") {
    throw Error(path.string(),
                std::string("not a PNG (OpenImageIO reads it as ") + in->format_name() + ")");
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels >= 3 ? 3 : 1;
  std::vector<std::uint8_t> data(static_cast<std::size_t>(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, data.data())) {
    throw Error(path.string(), one_line(in->geterror()));
  }
  if (channels == 3) return Image8{spec.width, spec.height, std::move(data)};
  Image8 image{spec.width, spec.height, std::vector<std::uint8_t>(3 * data.size())};
  for (std::size_t i = 0; i < data.size(); ++i) {
    std::fill_n(image.rgb.begin() + static_cast<std::ptrdiff_t>(3 * i), 3, data[i]);
  }
  return image;
}

}  // namespace lasyn
