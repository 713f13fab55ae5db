// Binary copies of a halo folder's meshes (remesh/halo_cache.h).
#include "remesh/halo_cache.h"

#include "core/atomic_file.h"
#include "core/errors.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace ecgtwin::remesh {

namespace {
constexpr char kMagic[] = "ECGTWIN-TETMESH1";  // 16 bytes, no terminator written

template <class T> void put(std::ostream& os, const T* p, size_t n) {
  os.write(reinterpret_cast<const char*>(p), std::streamsize(n * sizeof(T)));
}

void put_arrays(std::ostream& os, const DataArrays& arrays) {
  for (const auto& [name, a] : arrays) {
    const std::int64_t len = std::int64_t(name.size()), cols = a.cols();
    put(os, &len, 1);
    os.write(name.data(), std::streamsize(len));
    put(os, &cols, 1);
    put(os, a.data(), size_t(a.size()));
  }
}

// Reads exactly n items into p (FormatError if the file ends first).
struct Reader {
  std::string path;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f{nullptr, &std::fclose};
  template <class T> void get(T* p, size_t n) {
    advise_huge_pages(p, n * sizeof(T));
    if (n && std::fread(p, sizeof(T), n, f.get()) != n) throw FormatError(path, "mesh cache is truncated");
  }
  std::int64_t count(std::int64_t max, const char* what) {
    std::int64_t n = 0;
    get(&n, 1);
    if (n < 0 || n > max) throw FormatError(path, std::string("mesh cache has an impossible ") + what + " (" + std::to_string(n) + ")");
    return n;
  }
};

void get_arrays(Reader& r, DataArrays& arrays, std::int64_t n_arrays, long rows) {
  for (std::int64_t k = 0; k < n_arrays; ++k) {
    std::string name(size_t(r.count(4096, "array name length")), '\0');
    r.get(name.data(), name.size());
    const std::int64_t cols = r.count(1 << 16, "array column count");
    DataArray a(rows, long(cols));
    r.get(a.data(), size_t(a.size()));
    arrays[name] = std::move(a);
  }
}
} // namespace


void write_mesh_cache(const std::string& path, const TetMesh& m, std::int64_t source_bytes) {
  write_atomically(path, [&](std::ostream& os) {
    os.write(kMagic, 16);
    const std::int64_t n[7] = {source_bytes, m.V.rows(), m.T.rows(), m.fibre.rows(), m.sheet.rows(),
                               std::int64_t(m.point_data.size()), std::int64_t(m.cell_data.size())};
    put(os, n, 7);
    put(os, m.V.data(), size_t(m.V.size()));
    put(os, m.T.data(), size_t(m.T.size()));
    put(os, m.tag.data(), size_t(m.tag.size()));
    put(os, m.fibre.data(), size_t(m.fibre.size()));
    put(os, m.sheet.data(), size_t(m.sheet.size()));
    put_arrays(os, m.point_data);
    put_arrays(os, m.cell_data);
  });
}

TetMesh read_mesh_cache(const std::string& path, std::int64_t& source_bytes) {
  Reader r;
  r.path = path;
  r.f.reset(std::fopen(staged_name(path).c_str(), "rb"));
  if (!r.f) throw IoError(path + ": cannot open: " + std::strerror(errno));
  char magic[16];
  r.get(magic, 16);
  if (std::memcmp(magic, kMagic, 16) != 0) throw FormatError(path, "not a mesh cache (expected the header " + std::string(kMagic) + ")");
  source_bytes = r.count(std::int64_t(1) << 50, "source size");
  const std::int64_t nv = r.count(std::int64_t(1) << 31, "point count"), nt = r.count(std::int64_t(1) << 31, "tet count");
  const std::int64_t nf = r.count(nt, "fibre count"), ns = r.count(nt, "sheet count");
  const std::int64_t npa = r.count(1024, "point array count"), nca = r.count(1024, "cell array count");
  if ((nf != 0 && nf != nt) || (ns != 0 && ns != nt)) throw FormatError(path, "mesh cache fibres/sheets are neither empty nor one per tet");
  TetMesh m;
  m.V.resize(long(nv), 3), m.T.resize(long(nt), 4), m.tag.resize(long(nt));
  m.fibre.resize(long(nf), 3), m.sheet.resize(long(ns), 3);
  r.get(m.V.data(), size_t(m.V.size()));
  r.get(m.T.data(), size_t(m.T.size()));
  r.get(m.tag.data(), size_t(m.tag.size()));
  r.get(m.fibre.data(), size_t(m.fibre.size()));
  r.get(m.sheet.data(), size_t(m.sheet.size()));
  get_arrays(r, m.point_data, npa, long(nv));
  get_arrays(r, m.cell_data, nca, long(nt));
  if (std::fgetc(r.f.get()) != EOF) throw FormatError(path, "mesh cache has bytes after its last array");
  if (nt > 0 && (m.T.minCoeff() < 0 || m.T.maxCoeff() >= nv)) throw FormatError(path, "mesh cache tet refers to a point out of range");
  return m;
}

} // namespace ecgtwin::remesh
