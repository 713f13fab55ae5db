// bench_io_make_block N OUT.vtu [--zlib]: writes an N×N×N Kuhn block (6·N³ tets) with
// tags, fibres and one point array, for the I/O benchmark (N = 96 gives 5.3M tets).
#include "io/read_mesh.h"
#include "geometry/make_block.h"

#include <cstdlib>
#include <cstring>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: bench_io_make_block N OUT.vtu [--zlib]\n";
    return 2;
  }
  ecgtwin::BlockOptions b;
  b.nx = b.ny = b.nz = std::atoi(argv[1]);
  b.size = {120, 120, 120};
  ecgtwin::TetMesh m = ecgtwin::make_block(b);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) m.tag(t) = int(t % 13) + 1;
  m.fibre = ecgtwin::Vectors::Zero(m.T.rows(), 3);
  m.fibre.col(0).setOnes();
  m.point_data["activation"] = m.V.col(0) * 0.37;
  ecgtwin::WriteOptions o;
  o.compress = argc > 3 && !std::strcmp(argv[3], "--zlib");
  ecgtwin::write_mesh(argv[2], m, o);
  std::cout << m.T.rows() << " tets, " << m.V.rows() << " points\n";
  return 0;
}
