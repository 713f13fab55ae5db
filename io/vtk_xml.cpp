// VTK XML writers: write_vtu and write_vtp (readers in vtk_xml_read.cpp). Binary output
// is one <AppendedData encoding="raw"> section with UInt64 headers (optionally zlib);
// ASCII output has every array inline.
#include "io/formats.h"
#include "io/vtk_xml_codec.h"

#include <algorithm>
#include <cstring>
#include <memory>

namespace ecgtwin::io {
namespace {
using namespace vtk;

// Arrays that alias the mesh's memory; `fill` converts on the fly.
OutArray doubles(std::string name, const double* p, size_t n, int ncomp) {
  return {std::move(name), Scalar::Float64, ncomp, n,
          [p](size_t f, size_t k, char* d) { std::memcpy(d, p + f, k * 8); }};
}
OutArray int32s(std::string name, const int* p, size_t n) {
  return {std::move(name), Scalar::Int32, 1, n,
          [p](size_t f, size_t k, char* d) {
            for (size_t i = 0; i < k; ++i) {
              const int32_t v = p[f + i];
              std::memcpy(d + 4 * i, &v, 4);
            }
          }};
}
OutArray int64s(std::string name, const int* p, size_t n) {
  return {std::move(name), Scalar::Int64, 1, n,
          [p](size_t f, size_t k, char* d) {
            for (size_t i = 0; i < k; ++i) {
              const int64_t v = p[f + i];
              std::memcpy(d + 8 * i, &v, 8);
            }
          }};
}
OutArray end_offsets(size_t ncells, int nv) {
  return {"offsets", Scalar::Int64, 1, ncells, [nv](size_t f, size_t k, char* d) {
            for (size_t i = 0; i < k; ++i) {
              const int64_t v = int64_t(f + i + 1) * nv;
              std::memcpy(d + 8 * i, &v, 8);
            }
          }};
}
OutArray cell_types(size_t ncells, uint8_t type) {
  return {"types", Scalar::UInt8, 1, ncells,
          [type](size_t, size_t k, char* d) { std::memset(d, type, k); }};
}

// Every array of `arrays` whose name is not taken yet (a cell array called "tag" would
// otherwise be written twice).
void add_data(std::vector<OutArray>& v, const DataArrays& arrays) {
  for (const auto& entry : arrays) { // no structured binding: clang 14 cannot capture one
    const std::string& name = entry.first;
    const DataArray& a = entry.second;
    if (std::none_of(v.begin(), v.end(), [&](const OutArray& o) { return o.name == name; }))
      v.push_back(doubles(name, a.data(), size_t(a.size()), int(a.cols())));
  }
}

struct Sections {
  std::vector<OutArray> point_data, cell_data, points, cells;
};

// Writes the whole document: `dataset` is UnstructuredGrid or PolyData, `counts` the
// attributes of <Piece>, `cells_tag` Cells or Polys.
void write_document(std::ostream& os, const char* dataset, const std::string& counts,
                    const char* cells_tag, const Sections& s, const WriteOptions& o) {
  const bool binary = o.binary;
  const bool zlib = binary && o.compress;
  std::vector<std::unique_ptr<EncodedArray>> enc;
  auto all = {&s.point_data, &s.cell_data, &s.points, &s.cells};
  if (binary)
    for (auto* list : all)
      for (const auto& a : *list) enc.push_back(std::make_unique<EncodedArray>(encode(a, zlib)));
  std::string head = "<?xml version=\"1.0\"?>\n<VTKFile type=\"";
  head += dataset;
  head += "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"";
  if (zlib) head += " compressor=\"vtkZLibDataCompressor\"";
  head += ">\n  <";
  head += dataset;
  head += ">\n    <Piece " + counts + ">\n";
  os << head;
  size_t offset = 0, k = 0;
  auto section = [&](const char* tag, const std::vector<OutArray>& arrays) {
    os << "      <" << tag << ">\n";
    for (const auto& a : arrays) {
      os << "        <DataArray type=\"" << scalar_xml_name(a.type) << "\" Name=\""
         << xml_escape(a.name) << "\"";
      if (a.ncomp != 1) os << " NumberOfComponents=\"" << a.ncomp << "\"";
      if (binary) {
        os << " format=\"appended\" offset=\"" << offset << "\"/>\n";
        offset += enc[k++]->size();
      } else {
        os << " format=\"ascii\">\n";
        write_ascii(os, a, a.ncomp == 1 ? 6 : a.ncomp);
        os << "        </DataArray>\n";
      }
    }
    os << "      </" << tag << ">\n";
  };
  section("PointData", s.point_data);
  section("CellData", s.cell_data);
  section("Points", s.points);
  section(cells_tag, s.cells);
  os << "    </Piece>\n  </" << dataset << ">\n";
  if (binary) {
    os << "  <AppendedData encoding=\"raw\">\n   _";
    for (const auto& e : enc) write_encoded(os, *e);
    // meshio drops everything after the last newline before </AppendedData>.
    os << "\n  </AppendedData>\n";
  }
  os << "</VTKFile>\n";
}

} // namespace

void write_vtu(std::ostream& os, const TetMesh& m, const WriteOptions& o) {
  const size_t nv = size_t(m.V.rows()), nt = size_t(m.T.rows());
  Sections s;
  add_data(s.point_data, m.point_data);
  s.cell_data.push_back(int32s("tag", m.tag.data(), nt));
  if (m.fibre.rows() > 0) s.cell_data.push_back(doubles("fibre", m.fibre.data(), 3 * nt, 3));
  if (m.sheet.rows() > 0) s.cell_data.push_back(doubles("sheet", m.sheet.data(), 3 * nt, 3));
  add_data(s.cell_data, m.cell_data);
  s.points.push_back(doubles("Points", m.V.data(), 3 * nv, 3));
  s.cells.push_back(int64s("connectivity", m.T.data(), 4 * nt));
  s.cells.push_back(end_offsets(nt, 4));
  s.cells.push_back(cell_types(nt, kVtkTetra));
  const std::string counts = "NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" +
                             std::to_string(nt) + "\"";
  write_document(os, "UnstructuredGrid", counts, "Cells", s, o);
}

void write_vtp(std::ostream& os, const SurfaceMesh& m, const WriteOptions& o) {
  const size_t nv = size_t(m.V.rows()), nf = size_t(m.F.rows());
  Sections s;
  add_data(s.point_data, m.point_data);
  if (m.label.size() > 0) s.cell_data.push_back(int32s("label", m.label.data(), nf));
  add_data(s.cell_data, m.cell_data);
  s.points.push_back(doubles("Points", m.V.data(), 3 * nv, 3));
  s.cells.push_back(int64s("connectivity", m.F.data(), 3 * nf));
  s.cells.push_back(end_offsets(nf, 3));
  const std::string counts = "NumberOfPoints=\"" + std::to_string(nv) +
                             "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                             "NumberOfPolys=\"" + std::to_string(nf) + "\"";
  write_document(os, "PolyData", counts, "Polys", s, o);
}

} // namespace ecgtwin::io
