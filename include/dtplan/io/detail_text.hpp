#pragma once
/// \file
/// Internal helpers shared by the file readers and writers of io/: reading a whole file (the one
/// way every reader does, `.gz` included), a memory-mapped view of one, writing through a temporary
/// file, and exact number formatting.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/atomic_file.hpp>

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#if __has_include(<sys/mman.h>) && __has_include(<unistd.h>) && __has_include(<fcntl.h>)
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#define DTPLAN_HAS_MMAP 1
#else
#define DTPLAN_HAS_MMAP 0
#endif

namespace dtplan::io_detail {

/// The whole output of `gzip -dc path`, the text of a compressed file; no compression library needed.
inline std::string read_gzip_file(const std::filesystem::path& path) {
  std::string quoted = "'";
  for (char c : path.string()) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  const std::string command = "gzip -dc " + quoted + " 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw error({.message = "cannot run gzip to decompress", .where = source_location{path.string()}});
  std::string out;
  {
    // The gzip trailer holds the uncompressed size modulo 2^32: reserve it, so the text is not copied as it grows.
    std::ifstream raw(path, std::ios::binary | std::ios::ate);
    if (raw && raw.tellg() >= 4) {
      raw.seekg(-4, std::ios::end);
      unsigned char size[4] = {};
      raw.read(reinterpret_cast<char*>(size), 4);
      out.reserve(std::size_t{size[0]} | std::size_t{size[1]} << 8 | std::size_t{size[2]} << 16 | std::size_t{size[3]} << 24);
    }
  }
  char buffer[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, got);
  if (::pclose(pipe) != 0)
    throw error({.message = "gzip could not decompress the file", .where = source_location{path.string()},
                 .hint = "is it a gzip file, and is gzip installed?"});
  return out;
}

/// The whole file as a string; throws `error` naming the file when it cannot be read. A `.gz` file is
/// read through gzip, and `x` is read as `x.gz` when only the latter exists (PRISM's and Storm's
/// exports are often kept compressed). Files that are not regular (pipes, /dev/stdin) are read too.
inline std::string read_whole_file(const std::filesystem::path& given) {
  std::filesystem::path path = given;
  if (!std::filesystem::exists(path) && std::filesystem::exists(path.string() + ".gz")) path += ".gz";
  if (path.extension() == ".gz" && std::filesystem::is_regular_file(path)) return read_gzip_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path))
    throw error({.message = "cannot open the file", .where = source_location{.file = path.string()},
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
  if (in.bad()) throw error({.message = "error while reading file", .where = source_location{.file = path.string()}});
  return text;
}

/// A read-only view of a file's text: memory-mapped where the system allows it (POSIX), else read
/// into a string. A reader that consumes the text front to back calls `release_before(p)` now and then:
/// the mapped pages before `p` are handed back to the system, so a large file never sits in memory
/// whole beside the model being built from it. Pages released and touched again are read anew from the
/// file (the mapping is private and never written), so a stale view is never wrong, only slower.
class mapped_text {
 public:
  explicit mapped_text(const std::filesystem::path& path) {
#if DTPLAN_HAS_MMAP
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* base = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (base != MAP_FAILED) {
        base_ = static_cast<const char*>(base);
        size_ = static_cast<std::size_t>(st.st_size);
        released_ = base_;
        ::madvise(base, size_, MADV_SEQUENTIAL);
      }
    }
    if (fd >= 0) ::close(fd);
    if (base_) return;
#endif
    fallback_ = read_whole_file(path);
  }
  mapped_text(const mapped_text&) = delete;
  mapped_text& operator=(const mapped_text&) = delete;
  ~mapped_text() {
#if DTPLAN_HAS_MMAP
    if (base_) ::munmap(const_cast<char*>(base_), size_);
#endif
  }

  [[nodiscard]] std::string_view view() const noexcept {
    return base_ ? std::string_view(base_, size_) : std::string_view(fallback_);
  }

  /// Hands back the whole pages that end before `p` (a position in `view()`), keeping a margin behind it.
  void release_before(const char* p) noexcept {
#if DTPLAN_HAS_MMAP
    constexpr std::size_t margin = std::size_t{64} << 10;  // far more than any look-ahead token
    if (!base_ || p < base_ + margin) return;
    const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    const auto end = reinterpret_cast<std::uintptr_t>(p - margin) / page * page;
    const auto begin = reinterpret_cast<std::uintptr_t>(released_);
    if (end <= begin) return;
    ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
    released_ = reinterpret_cast<const char*>(end);
#else
    (void)p;
#endif
  }

 private:
  const char* base_ = nullptr;
  std::size_t size_ = 0;
  const char* released_ = nullptr;
  std::string fallback_;
};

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

/// Writes a file whole or not at all (`dtplan::write_file_atomically`).
template <class Writer>
void write_file_atomically(const std::filesystem::path& path, Writer&& writer) {
  dtplan::write_file_atomically(path, std::forward<Writer>(writer));
}

/// Lower-cased extension of a path (".pomdp", ".mdp", ...).
inline std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return ext;
}

}  // namespace dtplan::io_detail
