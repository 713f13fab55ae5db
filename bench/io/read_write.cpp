// bench_io_read_write IN OUT [--zlib] [--repeat K]: times read_mesh(IN) and
// write_mesh(OUT) (best of K), prints {"read_s": ..., "write_s": ..., "tets": ...}.
#include "io/read_mesh.h"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: bench_io_read_write IN OUT [--zlib] [--repeat K]\n";
    return 2;
  }
  ecgtwin::WriteOptions o;
  int repeat = 1;
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--zlib")) o.compress = true;
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::atoi(argv[++i]);
  }
  using clock = std::chrono::steady_clock;
  double best_read = 1e300, best_write = 1e300;
  long long tets = 0;
  for (int r = 0; r < repeat; ++r) {
    auto t0 = clock::now();
    const ecgtwin::TetMesh m = ecgtwin::read_mesh(argv[1]);
    auto t1 = clock::now();
    ecgtwin::write_mesh(argv[2], m, o);
    auto t2 = clock::now();
    best_read = std::min(best_read, std::chrono::duration<double>(t1 - t0).count());
    best_write = std::min(best_write, std::chrono::duration<double>(t2 - t1).count());
    tets = m.T.rows();
  }
  std::cout << "{\"read_s\": " << best_read << ", \"write_s\": " << best_write
            << ", \"tets\": " << tets << ", \"units\": \"s\"}\n";
  return 0;
}
