#pragma once
/// \file
/// A fixed-size set of states as a bitset (labels of DTMCs, targets, masks).
#include <dtplan/fwd.hpp>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dtplan {

class state_set {
 public:
  state_set() = default;
  explicit state_set(std::size_t num_states, bool value = false)
      : words_((num_states + 63) / 64, value ? ~std::uint64_t{0} : 0), size_(num_states) {
    trim();
  }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }  ///< the universe size
  [[nodiscard]] bool contains(std::size_t s) const { return (words_[s / 64] >> (s % 64)) & 1u; }
  [[nodiscard]] bool operator[](std::size_t s) const { return contains(s); }
  void insert(std::size_t s) { words_[s / 64] |= std::uint64_t{1} << (s % 64); }
  void erase(std::size_t s) { words_[s / 64] &= ~(std::uint64_t{1} << (s % 64)); }
  void set(std::size_t s, bool value) { value ? insert(s) : erase(s); }

  [[nodiscard]] std::size_t count() const noexcept {
    std::size_t n = 0;
    for (auto w : words_) n += static_cast<std::size_t>(std::popcount(w));
    return n;
  }
  [[nodiscard]] bool none() const noexcept { return count() == 0; }

  state_set& operator|=(const state_set& o) { for (std::size_t i = 0; i < words_.size(); ++i) words_[i] |= o.words_[i]; return *this; }
  state_set& operator&=(const state_set& o) { for (std::size_t i = 0; i < words_.size(); ++i) words_[i] &= o.words_[i]; return *this; }
  /// Removes every member of `o`.
  state_set& subtract(const state_set& o) { for (std::size_t i = 0; i < words_.size(); ++i) words_[i] &= ~o.words_[i]; return *this; }
  [[nodiscard]] state_set complement() const {
    state_set c = *this;
    for (auto& w : c.words_) w = ~w;
    c.trim();
    return c;
  }
  friend state_set operator|(state_set a, const state_set& b) { return a |= b; }
  friend state_set operator&(state_set a, const state_set& b) { return a &= b; }
  friend bool operator==(const state_set&, const state_set&) = default;

  /// Calls f(s) for every member, in increasing order.
  template <class F>
  void for_each(F&& f) const {
    for (std::size_t w = 0; w < words_.size(); ++w)
      for (std::uint64_t bits = words_[w]; bits != 0; bits &= bits - 1)
        f(w * 64 + static_cast<std::size_t>(std::countr_zero(bits)));
  }

  /// The members, in increasing order.
  [[nodiscard]] std::vector<state_index> members() const {
    std::vector<state_index> out;
    out.reserve(count());
    for_each([&](std::size_t s) { out.push_back(static_cast<state_index>(s)); });
    return out;
  }

 private:
  void trim() {
    if (size_ % 64 != 0 && !words_.empty()) words_.back() &= (std::uint64_t{1} << (size_ % 64)) - 1;
  }
  std::vector<std::uint64_t> words_;
  std::size_t size_ = 0;
};

}  // namespace dtplan
