// VTK XML (the "VTK File Formats" document of Kitware): UnstructuredGrid with one Piece, every
// DataArray format="appended" into one <AppendedData encoding="raw"> block after an
// underscore; header_type="UInt64" gives each array's byte count as 8 bytes, so grids past
// 4 GiB stay valid. Raw bytes need no base64 and no zlib; the files are little-endian, which
// byte_order states, and this writer refuses to build elsewhere.
#include "checkpoints/vtk.hpp"

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/persist.hpp"
#include "checkpoints/segments.hpp"
#include "checkpoints/xml_text.hpp"

#include <bit>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <tuple>

static_assert(std::endian::native == std::endian::little, "the VTK files are written as little-endian bytes");

namespace gs::ckpt::vtk {
namespace {

// The appended block, laid out before it is written: each array's offset (from the byte after
// the underscore) is known while the XML is written, and the bytes are copied once, straight
// into the file's text.
class Appended {
 public:
  template <class T>
  std::size_t add(const std::vector<T>& v) {
    const std::size_t at = size_;
    blocks_.push_back({reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T)});
    size_ += sizeof(std::uint64_t) + v.size() * sizeof(T);
    return at;
  }
  std::size_t size() const { return size_; }
  void append_to(std::string& out) const {
    for (const auto& [data, bytes] : blocks_) {
      const std::uint64_t n = bytes;
      out.append(reinterpret_cast<const char*>(&n), sizeof n);
      if (bytes) out.append(data, bytes);
    }
  }

 private:
  std::vector<std::pair<const char*, std::size_t>> blocks_;
  std::size_t size_ = 0;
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
  out.reserve(out.size() + data.size() + 64);
  data.append_to(out);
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

namespace gs::ckpt {
namespace {

const std::vector<double>* reals(const Group& g, const char* name) {
  const auto c = g.columns.find(name);
  return c == g.columns.end() ? nullptr : std::get_if<std::vector<double>>(&c->second);
}
const std::vector<std::int64_t>* integers(const Group& g, const char* name) {
  const auto c = g.columns.find(name);
  return c == g.columns.end() ? nullptr : std::get_if<std::vector<std::int64_t>>(&c->second);
}

// x y z triples of two columns (z = 0).
std::vector<double> triples(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> v(3 * a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    v[3 * k] = a[k];
    v[3 * k + 1] = b[k];
  }
  return v;
}

namespace st = names::state;
namespace pk = names::peak;

// Grains as vertex cells: every other column of the table a point array, (vx, vy) and
// (fx, fy) as the vectors velocity and force. The /state and /peak tables spell x and y alike.
vtk::Grid grains_grid(const Group& g) {
  const std::vector<double>& x = *reals(g, st::grains::x);
  const std::vector<double>& y = *reals(g, st::grains::y);
  vtk::Grid grid;
  grid.points = triples(x, y);
  for (std::size_t k = 0; k < x.size(); ++k) grid.add_cell(vtk::kVertex, {static_cast<std::int64_t>(k)});
  const auto unit = [&](const std::string& name) {
    const auto u = g.units.find(name);
    return u == g.units.end() ? std::string() : u->second;
  };
  const std::tuple<const char*, const char*, const char*> vectors[] = {
      {"velocity", st::grains::vx, st::grains::vy}, {"force", st::grains::fx, st::grains::fy}};
  const auto in_vector = [&](const std::string& name) {
    if (name == st::grains::x || name == st::grains::y) return true;
    for (const auto& [v, a, b] : vectors)
      if (name == a || name == b) return true;
    return false;
  };
  for (const auto& [name, column] : g.columns) {
    if (in_vector(name)) continue;
    if (const auto* r = std::get_if<std::vector<double>>(&column); r && r->size() == x.size())
      grid.point_data.push_back({name, 1, *r, unit(name)});
    else if (const auto* i = std::get_if<std::vector<std::int64_t>>(&column); i && i->size() == x.size())
      grid.point_data.push_back({name, 1, std::vector<double>(i->begin(), i->end()), unit(name)});
  }
  for (const auto& [name, a, b] : vectors)
    if (reals(g, a) && reals(g, b) && reals(g, a)->size() == x.size())
      grid.point_data.push_back({name, 3, triples(*reals(g, a), *reals(g, b)), unit(a)});
  return grid;
}

// Contacts as their segments, each with its contact's float64 columns as cell arrays.
vtk::Grid contacts_grid(const Group& contacts, const Group& grains, double width) {
  const std::vector<std::int64_t>& ci = *integers(contacts, st::contacts::i);
  const Segments seg = contact_segments(*reals(grains, st::grains::x), *reals(grains, st::grains::y), ci,
                                        *integers(contacts, st::contacts::j), width);
  vtk::Grid grid;
  grid.points = seg.points;
  for (std::size_t k = 0; k < seg.size(); ++k)
    grid.add_cell(vtk::kLine, {static_cast<std::int64_t>(2 * k), static_cast<std::int64_t>(2 * k + 1)});
  for (const auto& [name, column] : contacts.columns) {
    const auto* r = std::get_if<std::vector<double>>(&column);
    if (!r || r->size() != ci.size()) continue;
    std::vector<double> per_segment(seg.size());
    for (std::size_t k = 0; k < seg.size(); ++k) per_segment[k] = (*r)[static_cast<std::size_t>(seg.contact[k])];
    const auto u = contacts.units.find(name);
    grid.cell_data.push_back({name, 1, std::move(per_segment), u == contacts.units.end() ? "" : u->second});
  }
  grid.cell_data.push_back({"contact", 1, std::vector<double>(seg.contact.begin(), seg.contact.end()), "1"});
  return grid;
}

// The drawn tables of a checkpoint: the .vtu part names and where their data is.
struct Part {
  const char* prefix;          // of the .vtu part names
  const char* grains;          // group keys
  const char* contacts;
  const char* box;             // the group whose attribute `width` is the period
  const char* width;
};
constexpr Part kParts[] = {
    {"", st::grains::kGroup, st::contacts::kGroup, st::walls::kGroup, st::walls::width},
    {"peak-", pk::grains::kGroup, pk::contacts::kGroup, pk::kGroup, pk::width},
};

}  // namespace

std::vector<std::pair<std::filesystem::path, std::string>> checkpoint_vtk(const Checkpoint& c,
                                                                          const std::filesystem::path& h5) {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  const auto time = c.root.find(names::root::time);
  const double t =
      time != c.root.end() && std::holds_alternative<double>(time->second) ? std::get<double>(time->second) : 0.0;
  const std::string stem = h5.stem().string();
  std::vector<vtk::DataSet> sets;
  const auto write = [&](const std::string& part, const vtk::Grid& grid) {
    const std::string file = stem + "-" + part + ".vtu";
    files.emplace_back(h5.parent_path() / file, vtk::render_vtu(grid));
    sets.push_back({t, static_cast<int>(sets.size()), part, file});
  };
  for (const Part& p : kParts) {
    const auto grains = c.groups.find(p.grains);
    if (grains == c.groups.end() || !reals(grains->second, st::grains::x) || !reals(grains->second, st::grains::y))
      continue;
    write(std::string(p.prefix) + "grains", grains_grid(grains->second));
    const auto box = c.groups.find(p.box);
    const auto contacts = c.groups.find(p.contacts);
    if (box == c.groups.end() || contacts == c.groups.end() || !integers(contacts->second, st::contacts::i) ||
        !integers(contacts->second, st::contacts::j))
      continue;
    const auto width = box->second.attributes.find(p.width);
    if (width == box->second.attributes.end() || !std::holds_alternative<double>(width->second)) continue;
    write(std::string(p.prefix) + "contacts",
          contacts_grid(contacts->second, grains->second, std::get<double>(width->second)));
  }
  files.emplace_back(std::filesystem::path(h5).replace_extension(".pvd"), vtk::render_pvd(sets));
  return files;
}

std::filesystem::path write_checkpoint_vtk(const std::filesystem::path& h5, const std::filesystem::path& dir) {
  const Checkpoint c = read(h5);
  std::filesystem::path target = h5;
  if (!dir.empty()) {
    std::filesystem::create_directories(dir);
    target = dir / h5.filename();
  }
  std::filesystem::path pvd;
  for (const auto& [path, bytes] : checkpoint_vtk(c, target)) {
    write_text_durably(path, bytes);
    pvd = path;  // the .pvd comes last
  }
  return pvd;
}

}  // namespace gs::ckpt
