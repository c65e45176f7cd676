#pragma once
/// \file
/// `ideal_controller`: the paper's deterministic agent. A move of (dx, dy, dz)
/// grid steps takes the hand from its workspace cell straight to the cell that
/// many steps away; nothing can go wrong on the way.
#include <dtplan/core/error.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/discretise/uniform_grid.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

namespace dtplan {

/// What a controller does with a move that would leave the workspace box.
enum class edge_rule {
  /// Each axis is clamped to the box on its own: a move (+1, +1, 0) from a cell on the
  /// upper x face still moves in y. This is issue 6's rule and the default.
  clamp,
  /// The whole move is rejected and the robot stays in its cell, as the paper's own
  /// code did when a move left the space.
  stay,
};

/// Deterministic grid moves on the robot's workspace.
///
/// - `state_type` is a workspace cell index (mixed radix of `uniform_grid<3>`, axis 0 fastest);
/// - `action_type` is a move in grid steps per axis;
/// - `apply(cell, move)` is the one-point distribution on the reached cell.
///
/// Complexity: O(1) per call (one small allocation for the distribution; use `next`
/// to avoid it). Throws `error` when `cell` is not a cell of the workspace.
class ideal_controller {
 public:
  using state_type = std::size_t;
  using action_type = std::array<int, 3>;

  ideal_controller() = default;
  explicit ideal_controller(uniform_grid<3> workspace, edge_rule edge = edge_rule::clamp)
      : workspace_(std::move(workspace)), edge_(edge) {
    if (workspace_.size() > std::numeric_limits<std::uint32_t>::max())
      throw error({.message = "workspace grid too large for 32-bit state indices",
                   .expected = "at most 2^32 - 1 cells", .found = std::to_string(workspace_.size())});
  }

  [[nodiscard]] const uniform_grid<3>& workspace() const noexcept { return workspace_; }
  [[nodiscard]] edge_rule edge() const noexcept { return edge_; }
  [[nodiscard]] std::size_t num_states() const noexcept { return workspace_.size(); }

  /// The reached cell. The move is applied from the cell's indices, so it is exact
  /// (no floating-point position is involved).
  [[nodiscard]] state_type next(state_type cell, const action_type& move) const {
    check_cell(cell);
    auto c = workspace_.cell_of(cell);
    auto out = c;
    for (std::size_t k = 0; k < 3; ++k) {
      const long long n = static_cast<long long>(workspace_.count(k));
      const long long j = static_cast<long long>(c[k]) + move[k];
      if (j < 0 || j >= n) {
        if (edge_ == edge_rule::stay) return cell;
        out[k] = static_cast<std::size_t>(j < 0 ? 0 : n - 1);
      } else {
        out[k] = static_cast<std::size_t>(j);
      }
    }
    return workspace_.index_of(out);
  }

  /// The one-point distribution on `next(cell, move)`.
  [[nodiscard]] sparse_distribution apply(state_type cell, const action_type& move) const {
    return sparse_distribution::point(static_cast<std::uint32_t>(next(cell, move)));
  }

 private:
  void check_cell(state_type cell) const {
    if (cell >= workspace_.size())
      throw error({.message = "robot state is not a workspace cell",
                   .expected = "a cell index below " + std::to_string(workspace_.size()),
                   .found = std::to_string(cell)});
  }

  uniform_grid<3> workspace_{};
  edge_rule edge_ = edge_rule::clamp;
};

}  // namespace dtplan
