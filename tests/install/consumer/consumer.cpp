// Uses two installed ecgtwin libraries: writes a block mesh, reads it back, and prints its
// tet count, volume and the number of standard leads (checked by install_check.py).
#include "analysis/ecg.h"
#include "io/read_mesh.h"
#include "geometry/make_block.h"
#include "geometry/mesh_quality.h"

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  ecgtwin::BlockOptions block;
  block.nx = 3, block.ny = 4, block.nz = 5;
  block.size = {30, 40, 50};
  ecgtwin::write_mesh(argv[1], ecgtwin::make_block(block));
  const ecgtwin::TetMesh mesh = ecgtwin::read_mesh(argv[1]);
  double volume = 0;
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    volume += ecgtwin::tet_signed_volume(mesh.V.row(mesh.T(t, 0)).transpose(), mesh.V.row(mesh.T(t, 1)).transpose(),
                                         mesh.V.row(mesh.T(t, 2)).transpose(), mesh.V.row(mesh.T(t, 3)).transpose());
  std::printf("tets %lld volume %.6f leads %zu\n", static_cast<long long>(mesh.T.rows()), volume,
              ecgtwin::analysis::standard_leads().size());
  return 0;
}
