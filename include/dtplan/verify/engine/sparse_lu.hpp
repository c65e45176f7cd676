#pragma once
/// \file
/// `engine::sparse_lu(system, settings)`: Eigen's SparseLU on the whole system, then a certificate. With
/// z = (I − A)⁻¹·1 (expected steps inside the system), the vectors x ± δz are checked to be an upper and
/// a lower fixed-point bound (F(u) ≤ u, F(l) ≥ l for F(y) = b + A·y), which proves x* ∈ [x − δz, x + δz];
/// δ starts at the residual and grows until the check passes (at most 40 times). For small models, and
/// the only file of the checker that includes SparseLU. The component order is not used.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/engine/fixpoint_system.hpp>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace dtplan::engine {

/// Throws `error` when I − A is singular. Unproved bounds (the certificate failed) are the trivial ones,
/// [0, 1] or [0, ∞), with status `iteration_limit`.
[[nodiscard]] inline interval_solution sparse_lu(const fixpoint_system& m, const engine_settings& settings) {
  const bool probabilities = settings.kind == quantity_kind::probability;
  const auto size = static_cast<Eigen::Index>(m.size());
  std::vector<Eigen::Triplet<real>> triplets;
  triplets.reserve(m.values.size() + m.size());
  for (Eigen::Index i = 0; i < size; ++i) {
    triplets.emplace_back(i, i, 1.0);
    for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e)
      triplets.emplace_back(i, static_cast<Eigen::Index>(m.columns[e]), -m.values[e]);
  }
  Eigen::SparseMatrix<real> a(size, size);
  a.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<real>> lu;
  lu.compute(a);
  if (lu.info() != Eigen::Success) throw error("sparse LU failed: the equation system is singular");
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(m.b.data(), size);
  const Eigen::VectorXd x = lu.solve(b);
  const Eigen::VectorXd z = lu.solve(Eigen::VectorXd::Ones(size));
  interval_solution out;
  out.status = check_status::converged;
  out.iterations = 1;
  auto apply = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd image(size);
    for (Eigen::Index i = 0; i < size; ++i) {
      real sum = m.b[i];
      for (std::size_t e = m.offsets[i]; e < m.offsets[i + 1]; ++e) sum += m.values[e] * y[m.columns[e]];
      image[i] = sum;
    }
    return image;
  };
  const Eigen::VectorXd residual = apply(x) - x;
  real delta = residual.cwiseAbs().maxCoeff() + std::numeric_limits<real>::min();
  for (int attempt = 0; attempt < 40; ++attempt, delta *= 4) {
    if ((z.array() <= 0).any()) break;
    const Eigen::VectorXd up = x + delta * z, down = x - delta * z;
    if (((apply(up) - up).array() <= 0).all() && ((apply(down) - down).array() >= 0).all()) {
      out.lo.resize(m.size());
      out.hi.resize(m.size());
      for (Eigen::Index i = 0; i < size; ++i) {
        const auto k = static_cast<std::size_t>(i);
        out.lo[k] = probabilities ? std::clamp(down[i], 0.0, 1.0) : std::max(down[i], 0.0);
        out.hi[k] = probabilities ? std::clamp(up[i], 0.0, 1.0) : up[i];
      }
      return out;
    }
  }
  out.status = check_status::iteration_limit;
  out.lo.assign(m.size(), 0.0);
  out.hi.assign(m.size(), probabilities ? 1.0 : std::numeric_limits<real>::infinity());
  return out;
}

}  // namespace dtplan::engine
