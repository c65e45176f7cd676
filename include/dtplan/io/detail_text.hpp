#pragma once
/// \file
/// Internal helpers shared by the file readers and writers of io/: reading a whole
/// file, writing through a temporary file, and exact number formatting.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

namespace dtplan::io_detail {

/// The whole file as a string; throws `error` naming the file when it cannot be read.
inline std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw error({.message = "cannot open file", .where = {.file = path.string()},
                 .hint = "check that the file exists and is readable"});
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::string text;
  if (!ec) {
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), static_cast<std::streamsize>(size));
    text.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    std::ostringstream buffer;
    buffer << in.rdbuf();
    text = std::move(buffer).str();
  }
  if (in.bad()) throw error({.message = "error while reading file", .where = {.file = path.string()}});
  return text;
}

/// Shortest decimal text that reads back to exactly `x` (`precision` 0), or `%.*g` with the given precision.
inline std::string format_real(real x, int precision = 0) {
  char buffer[64];
  if (precision <= 0) {
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
    return std::string(buffer, r.ptr);
  }
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, x);
  return buffer;
}

/// Writes a file through `writer(std::ostream&)` into a temporary file next to it, then renames it,
/// so that an interrupted run never leaves a half-written file behind.
template <class Writer>
void write_file_atomically(const std::filesystem::path& path, Writer&& writer) {
  auto tmp = path;
  tmp += ".tmp-dtplan";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw error({.message = "cannot create file", .where = {.file = tmp.string()},
                   .hint = "check that the directory exists and is writable"});
    try {
      writer(out);
    } catch (...) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw error({.message = "error while writing file", .where = {.file = tmp.string()}});
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw error({.message = "cannot rename the temporary file into place: " + ec.message(),
                 .where = {.file = path.string()}});
  }
}

/// Lower-cased extension of a path (".pomdp", ".mdp", ...).
inline std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return ext;
}

}  // namespace dtplan::io_detail
