#pragma once
/// \file
/// `chunked_vector<T>`: an append-only array stored in fixed-size chunks, for the solvers' pooled
/// storage (belief-tree nodes, children, belief entries).
///
/// Why not std::vector: growing one copies every element into a block twice the size, so at that
/// moment the process holds three times what it needs, and the peak resident size is what a user
/// of a memory-bound solver hits. Chunks are never moved; an index stays valid, and a run of `n`
/// elements allocated together stays contiguous (so it can be handed out as a span).
#include <algorithm>
#include <bit>
#include <cstddef>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

namespace dtplan::detail {

template <class T>
  requires std::is_trivially_copyable_v<T>
class chunked_vector {
 public:
  /// \param longest_run the longest run `append` will be asked for: chunks hold at least that many.
  /// \param min_chunk_log2 log2 of the smallest chunk, in elements.
  explicit chunked_vector(std::size_t longest_run = 1, unsigned min_chunk_log2 = 12)
      : shift_(std::max<unsigned>(min_chunk_log2, static_cast<unsigned>(std::bit_width(longest_run > 0 ? longest_run - 1 : 0)))),
        mask_((std::size_t{1} << shift_) - 1) {}

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] T& operator[](std::size_t i) noexcept { return chunks_[i >> shift_][i & mask_]; }
  [[nodiscard]] const T& operator[](std::size_t i) const noexcept { return chunks_[i >> shift_][i & mask_]; }

  /// The first index of `n` new contiguous elements, left as they are: the caller writes them (and
  /// may be moving a run down onto them, which clearing them first would destroy). When they do not
  /// fit in the last chunk its tail is skipped: at most one run's worth per chunk is wasted.
  /// Precondition: n ≤ the longest run given to the constructor.
  std::size_t append(std::size_t n) {
    const std::size_t chunk = std::size_t{1} << shift_;
    if ((size_ & mask_) + n > chunk && (size_ & mask_) != 0) size_ = (size_ | mask_) + 1;
    while (((size_ + n + mask_) >> shift_) > chunks_.size())
      // new T[] without () leaves trivial types unwritten: pages never used are never resident.
      chunks_.push_back(std::unique_ptr<T[]>(new T[chunk]));
    const std::size_t first = size_;
    size_ += n;
    return first;
  }
  std::size_t push_back(const T& x) {
    const std::size_t i = append(1);
    (*this)[i] = x;
    return i;
  }
  /// The run [first, first + n), which `append` allocated together (or part of one).
  [[nodiscard]] std::span<T> run(std::size_t first, std::size_t n) noexcept {
    return n == 0 ? std::span<T>{} : std::span<T>(&(*this)[first], n);
  }
  [[nodiscard]] std::span<const T> run(std::size_t first, std::size_t n) const noexcept {
    return n == 0 ? std::span<const T>{} : std::span<const T>(&(*this)[first], n);
  }
  /// Forgets the elements from `n` on; the chunks stay allocated for reuse.
  void truncate(std::size_t n) noexcept {
    if (n < size_) size_ = n;
  }

 private:
  unsigned shift_;
  std::size_t mask_;
  std::size_t size_ = 0;
  std::vector<std::unique_ptr<T[]>> chunks_;
};

}  // namespace dtplan::detail
