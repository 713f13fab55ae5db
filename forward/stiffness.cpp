#include "forward/stiffness.h"

#include "geometry/errors.h"

#include <Eigen/LU>
#include <tbb/parallel_for.h>
#include <vector>

namespace ecgtwin {

SparseMatrix assemble_stiffness(const Points& V, const Tets& T, const Tensors& S) {
  const Eigen::Index nt = T.rows();
  std::vector<Eigen::Triplet<double>> trip(static_cast<size_t>(nt) * 16);
  std::vector<char> bad(static_cast<size_t>(nt), 0);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, nt), [&](const auto& r) {
    for (Eigen::Index t = r.begin(); t < r.end(); ++t) {
      Eigen::Matrix<double, 4, 3> G;
      double vol;
      tet_gradients(V.row(T(t, 0)).transpose(), V.row(T(t, 1)).transpose(),
                    V.row(T(t, 2)).transpose(), V.row(T(t, 3)).transpose(), G, vol);
      if (!(vol > 0)) bad[t] = 1;
      Eigen::Matrix3d s;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) s(a, b) = S(t, 3 * a + b);
      const Eigen::Matrix4d Ke = std::abs(vol) * G * s * G.transpose();
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          trip[16 * t + 4 * a + b] = Eigen::Triplet<double>(T(t, a), T(t, b), Ke(a, b));
    }
  });
  for (Eigen::Index t = 0; t < nt; ++t)
    if (bad[t]) throw AlgorithmError("tet " + std::to_string(t) + " is inverted or degenerate");
  SparseMatrix K(V.rows(), V.rows());
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

} // namespace ecgtwin
