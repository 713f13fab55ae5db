// Test helper for the meshio client test: converts meshes through read_mesh/write_mesh and
// dumps what was read, so that the Python test checks our readers and writers directly.
//   io_formats_tool convert IN OUT [--ascii]     volume mesh
//   io_formats_tool dump IN OUT.txt              V, then T and tag, as text (%.17g)
// Exit codes as the CLI: 3 on I/O or format errors, 2 on usage errors.
#include "core/errors.h"
#include "io/read_mesh.h"

#include <cstdio>
#include <iostream>
#include <string>

using namespace ecgtwin;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: io_formats_tool convert|dump IN OUT [--ascii]\n";
    return 2;
  }
  const std::string verb = argv[1], in = argv[2], out = argv[3];
  try {
    const TetMesh m = read_mesh(in);
    if (verb == "convert") {
      WriteOptions o;
      o.binary = !(argc > 4 && std::string(argv[4]) == "--ascii");
      write_mesh(out, m, o);
    } else if (verb == "dump") {
      FILE* f = std::fopen(out.c_str(), "w");
      if (!f) throw IoError(out + ": cannot open");
      std::fprintf(f, "%ld %ld\n", long(m.V.rows()), long(m.T.rows()));
      for (Eigen::Index i = 0; i < m.V.rows(); ++i)
        std::fprintf(f, "%.17g %.17g %.17g\n", m.V(i, 0), m.V(i, 1), m.V(i, 2));
      for (Eigen::Index t = 0; t < m.T.rows(); ++t)
        std::fprintf(f, "%d %d %d %d %d\n", m.T(t, 0), m.T(t, 1), m.T(t, 2), m.T(t, 3), m.tag(t));
      std::fclose(f);
    } else {
      throw UsageError("unknown verb " + verb);
    }
  } catch (const UsageError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const IoError& e) {
    std::cerr << e.what() << '\n';
    return 3;
  }
  return 0;
}
