// VTK XML (the "VTK File Formats" document of Kitware): UnstructuredGrid with one Piece, every
// DataArray format="appended" into one <AppendedData encoding="raw"> block after an
// underscore; header_type="UInt64" gives each array's byte count as 8 bytes, so grids past
// 4 GiB stay valid. Raw bytes need no base64 and no zlib; the files are little-endian, which
// byte_order states, and this writer refuses to build elsewhere.
#include "checkpoints/vtk.hpp"

#include <bit>
#include <charconv>
#include <cstring>
#include <stdexcept>

static_assert(std::endian::native == std::endian::little, "the VTK files are written as little-endian bytes");

namespace gs::ckpt::vtk {
namespace {

std::string escape_xml(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

// Shortest text that reads back as the same double (the times of a .pvd).
std::string shortest(double v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

// The appended block and the offsets into it, array after array.
class Appended {
 public:
  // Adds an array's bytes; returns its offset (from the byte after the underscore).
  template <class T>
  std::size_t add(const std::vector<T>& v) {
    const std::size_t at = bytes_.size();
    const std::uint64_t n = v.size() * sizeof(T);
    bytes_.append(reinterpret_cast<const char*>(&n), sizeof n);
    if (n) bytes_.append(reinterpret_cast<const char*>(v.data()), n);
    return at;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

void data_array(std::string& out, const char* type, const std::string& name, int components, std::size_t offset,
                const std::string& unit) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\" Name=\"" + escape_xml(name) + "\"";
  if (components != 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  if (!unit.empty()) out += " units=\"" + escape_xml(unit) + "\"";
  out += " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
}

void arrays(std::string& out, Appended& data, const std::vector<Array>& list, std::size_t tuples, const char* where) {
  for (const Array& a : list) {
    if (a.components < 1 || a.values.size() != tuples * static_cast<std::size_t>(a.components))
      throw std::invalid_argument(std::string("vtu: ") + where + " array " + a.name + " holds " +
                                  std::to_string(a.values.size()) + " values for " + std::to_string(tuples) +
                                  " tuples of " + std::to_string(a.components));
    data_array(out, "Float64", a.name, a.components, data.add(a.values), a.unit);
  }
}

}  // namespace

void Grid::add_cell(std::uint8_t type, std::initializer_list<std::int64_t> nodes) {
  connectivity.insert(connectivity.end(), nodes.begin(), nodes.end());
  offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  types.push_back(type);
}

std::string render_vtu(const Grid& g) {
  if (g.points.size() % 3 != 0) throw std::invalid_argument("vtu: points are not x y z triples");
  if (g.offsets.size() != g.types.size() ||
      (!g.offsets.empty() && static_cast<std::size_t>(g.offsets.back()) != g.connectivity.size()))
    throw std::invalid_argument("vtu: cell offsets, types and connectivity disagree");
  const std::size_t points = g.point_count(), cells = g.types.size();
  Appended data;
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<!-- Written by granular-solids (docs/CHECKPOINT.md); the units of an array are its units "
      "attribute. -->\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <UnstructuredGrid>\n"
      "    <Piece NumberOfPoints=\"" + std::to_string(points) + "\" NumberOfCells=\"" + std::to_string(cells) + "\">\n";
  out += "      <PointData>\n";
  arrays(out, data, g.point_data, points, "point");
  out += "      </PointData>\n      <CellData>\n";
  arrays(out, data, g.cell_data, cells, "cell");
  out += "      </CellData>\n      <Points>\n";
  data_array(out, "Float64", "Points", 3, data.add(g.points), "m");
  out += "      </Points>\n      <Cells>\n";
  data_array(out, "Int64", "connectivity", 1, data.add(g.connectivity), "");
  data_array(out, "Int64", "offsets", 1, data.add(g.offsets), "");
  data_array(out, "UInt8", "types", 1, data.add(g.types), "");
  out += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  out += data.bytes();
  out += "\n  </AppendedData>\n</VTKFile>\n";
  return out;
}

std::string render_pvd(const std::vector<DataSet>& sets) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<!-- Written by granular-solids (docs/CHECKPOINT.md): open in ParaView, which plays the time steps. -->\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const DataSet& d : sets)
    out += "    <DataSet timestep=\"" + shortest(d.time) + "\" group=\"\" part=\"" + std::to_string(d.part) +
           "\" name=\"" + escape_xml(d.name) + "\" file=\"" + escape_xml(d.file) + "\"/>\n";
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace gs::ckpt::vtk
