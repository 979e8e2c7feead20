#include "core/files.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/error.hpp"

namespace lasyn {
namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path.string(), "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::string content;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path.string(), "cannot determine the file size");
  content.resize(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(content.data(), size);
  if (!in) throw Error(path.string(), "read failed");
  return content;
}

fs::path temporary_sibling(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.parent_path() /
         fmt::format("{}.tmp-{}-{}", path.filename().string(), ::getpid(), counter++);
}

void create_parent_directories(const fs::path& path) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) throw Error(path.string(), "cannot create its directory: " + ec.message());
}

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  create_parent_directories(path);
  const fs::path temporary = temporary_sibling(path);
  try {
    write(temporary);
    std::error_code ec;
    fs::rename(temporary, path, ec);
    if (ec) throw Error(path.string(), "cannot move the finished file into place: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

void write_file(const fs::path& path, const std::string& content) {
  write_atomically(path, [&](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw Error(path.string(), "write failed");
  });
}

void write_directory_atomically(
    const std::filesystem::path& target,
    const std::function<void(const std::filesystem::path& staging)>& fill) {
  namespace fs = std::filesystem;
  const fs::path staging = target.string() + ".partial";
  const fs::path old = target.string() + ".old";
  fs::remove_all(staging);
  try {
    fs::create_directories(staging);
    fill(staging);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
  fs::remove_all(old);
  if (fs::exists(target)) fs::rename(target, old);
  fs::rename(staging, target);
  fs::remove_all(old);
}

}  // namespace lasyn
