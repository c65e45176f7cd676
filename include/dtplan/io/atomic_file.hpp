#pragma once
/// \file
/// Files written whole or not at all. An `atomic_ofstream` writes to a temporary name in the
/// target's directory (`.NAME.tmp-PID`) and renames it over the target when committed, after
/// flushing it to disk when it is `durable`: a run interrupted half-way (Ctrl-C, a full disk, an
/// exception) leaves nothing under the final name, so no later run can read a truncated model or
/// policy as if it were whole.
#include <dtplan/core/error.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <unistd.h>

namespace dtplan {

/// Whether a committed file is also flushed to the disk (fsync) before it is renamed into place.
enum class durability { flushed, synced };

class atomic_ofstream : public std::ofstream {
 public:
  atomic_ofstream() = default;
  /// Opens the temporary file; throws `error` naming the target when it cannot.
  explicit atomic_ofstream(std::filesystem::path target, durability d = durability::synced,
                           std::ios::openmode mode = std::ios::out | std::ios::trunc)
      : target_(std::move(target)), durability_(d) {
    // Appended piece by piece: GCC 12's -Wrestrict misfires on `"literal" + std::string&&`.
    std::string name = ".";
    name += target_.filename().string();
    name += ".tmp-";
    name += std::to_string(static_cast<long long>(::getpid()));
    temporary_ = target_.parent_path() / name;
    open(temporary_, mode);
    if (!is_open())
      throw error({.message = "cannot write the file", .where = source_location{.file = target_.string()},
                   .hint = "check that the directory exists and is writable"});
    done_ = false;
  }
  atomic_ofstream(atomic_ofstream&& o) noexcept
      : std::ofstream(std::move(o)), target_(std::move(o.target_)), temporary_(std::move(o.temporary_)),
        durability_(o.durability_), done_(std::exchange(o.done_, true)), exceptions_(o.exceptions_) {}
  atomic_ofstream& operator=(atomic_ofstream&&) = delete;
  atomic_ofstream(const atomic_ofstream&) = delete;

  /// Commits unless already done: a destructor run by an exception, or one whose stream failed,
  /// removes the temporary file instead. A commit that fails here is reported on stderr (a
  /// destructor cannot throw); call `commit()` to have it thrown.
  ~atomic_ofstream() override {
    if (done_) return;
    if (std::uncaught_exceptions() > exceptions_ || !good()) {
      discard();
      return;
    }
    try {
      commit();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
    }
  }

  /// Flushes, closes, syncs (when durable) and renames the file into place. Throws `error` when any
  /// step fails, having removed the temporary file.
  void commit() {
    if (done_) return;
    done_ = true;
    flush();
    const bool written = good();
    close();
    if (!written || fail()) {
      remove_temporary();
      throw error({.message = "error while writing the file (is the disk full?)", .where = source_location{.file = target_.string()}});
    }
    if (durability_ == durability::synced) {
      const int fd = ::open(temporary_.c_str(), O_RDONLY);
      const bool synced = fd >= 0 && ::fsync(fd) == 0;
      if (fd >= 0) ::close(fd);
      if (!synced) {
        remove_temporary();
        throw error({.message = "cannot flush the file to disk", .where = source_location{.file = target_.string()}});
      }
    }
    std::error_code ec;
    std::filesystem::rename(temporary_, target_, ec);
    if (ec) {
      remove_temporary();
      throw error({.message = "cannot move the written file into place: " + ec.message(), .where = source_location{.file = target_.string()}});
    }
  }

  /// Drops what was written; the target is left as it was.
  void discard() noexcept {
    done_ = true;
    close();
    remove_temporary();
  }

  [[nodiscard]] const std::filesystem::path& target() const noexcept { return target_; }
  [[nodiscard]] const std::filesystem::path& temporary() const noexcept { return temporary_; }

 private:
  void remove_temporary() noexcept {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
  std::filesystem::path target_, temporary_;
  durability durability_ = durability::synced;
  bool done_ = true;
  int exceptions_ = std::uncaught_exceptions();
};

/// Writes `path` through `writer(std::ostream&)`, whole or not at all (see `atomic_ofstream`).
template <class Writer>
void write_file_atomically(const std::filesystem::path& path, Writer&& writer, durability d = durability::synced) {
  atomic_ofstream out(path, d, std::ios::binary | std::ios::trunc);
  std::forward<Writer>(writer)(static_cast<std::ostream&>(out));
  out.commit();
}

}  // namespace dtplan
