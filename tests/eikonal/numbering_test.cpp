// The solver renumbers nodes and tets for memory locality and maps the times back: a mesh
// given in another numbering (nodes and tets shuffled, each tet's vertex order kept) gives
// the same times bit for bit, for both schemes, several fronts and a passive region.
// compute_activation gives a node stimulus the metric of the node's first active tet, so
// where fibres vary only the nodes are shuffled; with one fibre direction the tets too.
#include "forward/eikonal_activation.h"
#include "geometry/make_block.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace ecgtwin {
namespace {

/// A block with fibres rotating with x (or one direction) and a passive (blood, tag 2)
/// slab across part of it.
TetMesh test_block(bool rotating) {
  BlockOptions b;
  b.nx = b.ny = b.nz = 12;
  b.size = Eigen::Vector3d::Constant(12);
  TetMesh m = make_block(b);
  m.fibre.resize(m.T.rows(), 3);
  m.sheet.resize(m.T.rows(), 3);
  for (long t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += m.V.row(m.T(t, k)).transpose() / 4;
    const double a = rotating ? 0.1 * c.x() : 0.4;
    m.fibre.row(t) << std::cos(a), std::sin(a), 0.2;
    m.sheet.row(t) << 0, 0.2, 1;
    m.tag[t] = c.x() > 5 && c.x() < 7 && c.y() < 8 ? 2 : 1;
  }
  return m;
}

/// m with node i renamed new_of[i] and, if `tets`, the tets in a shuffled order.
TetMesh shuffled(const TetMesh& m, const std::vector<long>& new_of, bool tets, std::mt19937& rng) {
  std::vector<long> tet_of(std::size_t(m.T.rows()));
  std::iota(tet_of.begin(), tet_of.end(), 0L);
  if (tets) std::shuffle(tet_of.begin(), tet_of.end(), rng);
  TetMesh s = m;
  for (long i = 0; i < m.V.rows(); ++i) s.V.row(new_of[std::size_t(i)]) = m.V.row(i);
  for (long n = 0; n < m.T.rows(); ++n) {
    const long t = tet_of[std::size_t(n)];
    for (int k = 0; k < 4; ++k) s.T(n, k) = int(new_of[std::size_t(m.T(t, k))]);
    s.tag[n] = m.tag[t];
    s.fibre.row(n) = m.fibre.row(t);
    s.sheet.row(n) = m.sheet.row(t);
  }
  return s;
}

/// Both schemes: no node's time differs (bits; NaN equal to NaN) between m and m shuffled.
void expect_same_times(bool rotating) {
  const TetMesh m = test_block(rotating);
  std::mt19937 rng(7);
  std::vector<long> new_of(std::size_t(m.V.rows()));
  std::iota(new_of.begin(), new_of.end(), 0L);
  std::shuffle(new_of.begin(), new_of.end(), rng);
  const TetMesh s = shuffled(m, new_of, !rotating, rng);
  const long a = 1 + 13 * (2 + 13 * 3), b = 11 + 13 * (10 + 13 * 9), c = 3 + 13 * (11 + 13 * 2);
  std::vector<forward::StimulusSite> sites(3), moved(3);
  const long at[3] = {a, b, c};
  const double onset[3] = {0, 4.5, 9};
  for (int k = 0; k < 3; ++k) {
    sites[std::size_t(k)].name = moved[std::size_t(k)].name = "s" + std::to_string(k);
    sites[std::size_t(k)].onset_ms = moved[std::size_t(k)].onset_ms = onset[k];
    sites[std::size_t(k)].nodes = {at[k]};
    moved[std::size_t(k)].nodes = {new_of[std::size_t(at[k])]};
  }
  for (bool factored : {true, false}) {
    forward::ActivationOptions o;
    o.factored = factored;
    const forward::Activation t0 = forward::compute_activation(m, default_tag_table(), forward::default_cv_table(), sites, o);
    const forward::Activation t1 = forward::compute_activation(s, default_tag_table(), forward::default_cv_table(), moved, o);
    long differ = 0, passive = 0;
    for (long i = 0; i < m.V.rows(); ++i) {
      const double x = t0.time[i], y = t1.time[new_of[std::size_t(i)]];
      passive += std::isnan(x);
      differ += !(x == y || (std::isnan(x) && std::isnan(y)));
    }
    EXPECT_EQ(differ, 0) << "factored " << factored << ", rotating fibres " << rotating;
    EXPECT_GT(passive, 0); // the passive slab's inner nodes
    EXPECT_GT(t0.stats.meeting_fronts, 1) << "the fronts must meet for the test to mean anything";
  }
}

TEST(EikonalNumbering, ShuffledNodesGiveTheSameTimesBitForBit) { expect_same_times(true); }

TEST(EikonalNumbering, ShuffledNodesAndTetsGiveTheSameTimesBitForBit) { expect_same_times(false); }

} // namespace
} // namespace ecgtwin
