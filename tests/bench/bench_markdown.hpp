#pragma once

// The figures a benchmark hands on to tests/bench/RESULTS.md. Each benchmark builds one
// markdown section (a `##` heading naming the benchmark, a line saying what it measured, then
// tables) and writes it once, at the end, with write_markdown_section. ci/bench points
// LASYN_BENCH_MARKDOWN at one file per benchmark and assembles RESULTS.md from them; run by
// hand without it, a benchmark prints its section after its console output.

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "core/files.hpp"

namespace lasyn::bench {

// A markdown table, built row by row; every row has the header's number of cells.
class MarkdownTable {
 public:
  explicit MarkdownTable(std::vector<std::string> header) : header_(std::move(header)) {}

  void row(std::vector<std::string> cells) {
    cells.resize(header_.size());
    rows_.push_back(std::move(cells));
  }

  std::string str() const {
    std::string out = line(header_);
    out += '|';
    for (std::size_t i = 0; i < header_.size(); ++i) out += "---|";
    out += '\n';
    for (const std::vector<std::string>& cells : rows_) out += line(cells);
    return out;
  }

 private:
  static std::string line(const std::vector<std::string>& cells) {
    std::string out = "|";
    for (const std::string& cell : cells) out += " " + cell + " |";
    return out + "\n";
  }

  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Writes the benchmark's section to $LASYN_BENCH_MARKDOWN, or prints it when that is unset.
inline void write_markdown_section(const std::string& markdown) {
  const char* path = std::getenv("LASYN_BENCH_MARKDOWN");
  if (path == nullptr || *path == '\0') {
    std::printf("\n%s", markdown.c_str());
    std::fflush(stdout);
    return;
  }
  write_file(path, markdown);
}

}  // namespace lasyn::bench
