#include "geometry/submesh.h"

#include "core/atomic_file.h"
#include "core/parse_number.h"
#include "core/errors.h"

#include <algorithm>
#include <cstdint>

namespace ecgtwin {
namespace {

DataArray take_rows(const DataArray& a, const Eigen::VectorXi& rows) {
  DataArray out(rows.size(), a.cols());
  for (Eigen::Index i = 0; i < rows.size(); ++i) out.row(i) = a.row(rows[i]);
  return out;
}

Vectors take_rows(const Vectors& a, const Eigen::VectorXi& rows) {
  if (a.rows() == 0) return a;
  Vectors out(rows.size(), 3);
  for (Eigen::Index i = 0; i < rows.size(); ++i) out.row(i) = a.row(rows[i]);
  return out;
}

std::string tag_list(const std::vector<int>& tags) {
  std::string s;
  for (int t : tags) s += (s.empty() ? "" : ",") + std::to_string(t);
  return s.empty() ? "(none)" : s;
}

} // namespace

Submesh extract_cells(const TetMesh& m, const std::vector<char>& keep) {
  if (Eigen::Index(keep.size()) != m.T.rows())
    throw UsageError("extract_cells: keep has " + std::to_string(keep.size()) + " entries for " +
                     std::to_string(m.T.rows()) + " cells");
  Submesh s;
  const long kept = std::count_if(keep.begin(), keep.end(), [](char k) { return k != 0; });
  if (kept == 0) throw AlgorithmError("the selection keeps no cells");
  s.cell_parent.resize(kept);
  std::vector<int> local(size_t(m.V.rows()), -1);
  for (Eigen::Index t = 0, k = 0; t < m.T.rows(); ++t)
    if (keep[size_t(t)]) {
      s.cell_parent[k++] = int(t);
      for (int j = 0; j < 4; ++j) local[size_t(m.T(t, j))] = 0;
    }
  long np = 0;
  for (int& l : local)
    if (l == 0) l = int(np++);
  s.point_parent.resize(np);
  for (size_t p = 0; p < local.size(); ++p)
    if (local[p] >= 0) s.point_parent[local[p]] = int(p);

  TetMesh& out = s.mesh;
  out.V.resize(np, 3);
  for (Eigen::Index i = 0; i < np; ++i) out.V.row(i) = m.V.row(s.point_parent[i]);
  out.T.resize(kept, 4);
  out.tag.resize(kept);
  for (Eigen::Index i = 0; i < kept; ++i) {
    const int t = s.cell_parent[i];
    for (int j = 0; j < 4; ++j) out.T(i, j) = local[size_t(m.T(t, j))];
    out.tag[i] = m.tag[t];
  }
  out.fibre = take_rows(m.fibre, s.cell_parent);
  out.sheet = take_rows(m.sheet, s.cell_parent);
  for (const auto& [name, a] : m.point_data) out.point_data[name] = take_rows(a, s.point_parent);
  for (const auto& [name, a] : m.cell_data) out.cell_data[name] = take_rows(a, s.cell_parent);
  return s;
}

Submesh extract_submesh(const TetMesh& m, const std::vector<int>& tags) {
  std::vector<int> sorted = tags;
  std::sort(sorted.begin(), sorted.end());
  std::vector<char> keep(size_t(m.T.rows()));
  bool any = false;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    keep[size_t(t)] = std::binary_search(sorted.begin(), sorted.end(), m.tag[t]);
    any = any || keep[size_t(t)];
  }
  if (!any) throw AlgorithmError("no cell has tag " + tag_list(sorted));
  return extract_cells(m, keep);
}

std::vector<int> resolve_tags(const std::vector<std::string>& items, const TagTable& table) {
  std::vector<int> out;
  for (const std::string& item : items) {
    if (const std::optional<int> tag = parse_int(item)) {
      out.push_back(*tag);
      continue;
    }
    const std::vector<int> t = table.of(item);
    if (t.empty()) {
      std::string known;
      for (const auto& [name, list] : table.tags) known += (known.empty() ? "" : ", ") + name;
      throw UsageError("unknown tissue '" + item + "' (the tag table has: " + known + ")");
    }
    out.insert(out.end(), t.begin(), t.end());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void write_index_map(const std::string& path, const Eigen::VectorXi& ids) {
  write_atomically(path, [&](std::ostream& os) {
    std::vector<unsigned char> buf(size_t(ids.size()) * 4);
    for (Eigen::Index i = 0; i < ids.size(); ++i) {
      const auto u = static_cast<std::uint32_t>(ids[i]);
      for (int b = 0; b < 4; ++b) buf[size_t(i) * 4 + size_t(b)] = (u >> (8 * b)) & 0xff;
    }
    os.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size()));
  });
}

Eigen::VectorXi read_index_map(const std::string& path) {
  const std::string data = read_file(path);
  if (data.size() % 4)
    throw FormatError(path, "index map of " + std::to_string(data.size()) +
                                " bytes is not a whole number of 32-bit ids");
  Eigen::VectorXi ids(Eigen::Index(data.size() / 4));
  for (Eigen::Index i = 0; i < ids.size(); ++i) {
    std::uint32_t u = 0;
    for (int b = 0; b < 4; ++b)
      u |= std::uint32_t(static_cast<unsigned char>(data[size_t(i) * 4 + size_t(b)])) << (8 * b);
    ids[i] = static_cast<int>(u);
  }
  return ids;
}

} // namespace ecgtwin
