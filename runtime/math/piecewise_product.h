// Matrix products that never allocate: shared by the NDF kernels and the l-NSM step.
#pragma once
#include <Eigen/Core>

#include <algorithm>

namespace roam::math {

// Eigen packs both operands of a product into buffers of kc·mc and kc·nc scalars; above
// EIGEN_STACK_ALLOCATION_LIMIT (128 KiB) it mallocs them on every call. Splitting the product
// so each piece stays at or below 16384 floats (64 KiB) per buffer keeps it on the stack.
inline constexpr Eigen::Index kPieceFloats = 16384;

inline Eigen::Index PieceSize(Eigen::Index depth) { return std::clamp<Eigen::Index>(kPieceFloats / std::max<Eigen::Index>(depth, 1), 8, 4096); }

// dst = lhs · rhs (or dst += lhs · rhs). Operands must be plain matrices, blocks or
// transposes, so Eigen uses them in place without temporaries.
template <class Dst, class Lhs, class Rhs>
void Product(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool accumulate = false) {
  const Eigen::Index piece = PieceSize(lhs.cols());
  const Eigen::Index row_piece = std::min<Eigen::Index>(piece, 128);
  for (Eigen::Index r = 0; r < lhs.rows(); r += row_piece) {
    const Eigen::Index rows = std::min(row_piece, lhs.rows() - r);
    for (Eigen::Index c = 0; c < rhs.cols(); c += piece) {
      const Eigen::Index cols = std::min(piece, rhs.cols() - c);
      auto out = dst.block(r, c, rows, cols);
      if (accumulate) {
        out.noalias() += lhs.middleRows(r, rows) * rhs.middleCols(c, cols);
      } else {
        out.noalias() = lhs.middleRows(r, rows) * rhs.middleCols(c, cols);
      }
    }
  }
}

}  // namespace roam::math
