#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace lasyn {

// The whole content of a file; throws Error naming the file when it cannot be read.
std::string read_file(const std::filesystem::path& path);

// A name beside `path` for writing it before renaming it into place: unique within the
// process and across processes writing the same directory.
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

// Throws Error naming `path` when its parent directories are missing and cannot be created.
void create_parent_directories(const std::filesystem::path& path);

// Writes `path` so that it is either absent/unchanged or complete: `write` fills a temporary
// file next to it, which is renamed into place only when `write` returns. On an exception the
// temporary file is removed and the exception propagates. Creates missing parent directories.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

// The same for a whole directory: `fill` writes into TARGET.partial, which replaces `target` only
// when `fill` returns; on an exception the partial directory is removed and `target` is left as
// it was.
void write_directory_atomically(
    const std::filesystem::path& target,
    const std::function<void(const std::filesystem::path& staging)>& fill);

// write_atomically for text or bytes already in memory.
void write_file(const std::filesystem::path& path, const std::string& content);

}  // namespace lasyn
