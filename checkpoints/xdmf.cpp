// XDMF 2 sidecars (docs/CHECKPOINT.md, "Viewing in ParaView"). The XMF only describes the
// datasets already in the checkpoint; nothing is copied. Checked against ParaView 5.11's
// "XDMF Reader" (Xdmf2, vtkXdmfReader):
//  - grains are a Polyvertex topology (one vertex cell per grain) over an X_Y geometry, so
//    the two 1-D columns x and y are used as they are stored;
//  - contacts are a Polyline topology with two nodes per element whose connectivity is
//    JOIN($0, $1) of the columns i and j: Xdmf2's JOIN interleaves its arguments into the
//    C x 2 array (i0 j0 i1 j1 ...) that the topology needs.
#include "checkpoints/xdmf.hpp"

#include <charconv>
#include <optional>
#include <sstream>

#include "checkpoints/names.hpp"
#include "checkpoints/xml_text.hpp"

namespace gs::ckpt {
namespace {

namespace fs = std::filesystem;

using names::hdf5_path;

// The pairs of tables drawn: a grains table as points at (x, y), and the contacts between its
// rows as segments from row i to row j. Each grid is named by its group's path.
struct Drawn {
  const char* grains;  // group of the points
  const char* x;       // their position columns
  const char* y;
  const char* contacts;  // group of the segments
  const char* i;         // their row-index columns into `grains`
  const char* j;
};

namespace state = names::state;
namespace peak = names::peak;
constexpr Drawn kDrawn[] = {
    {state::grains::kGroup, state::grains::x, state::grains::y, state::contacts::kGroup, state::contacts::i,
     state::contacts::j},
    {peak::grains::kGroup, peak::grains::x, peak::grains::y, peak::contacts::kGroup, peak::contacts::i,
     peak::contacts::j},
};

std::size_t length(const Column& c) {
  return std::visit([](const auto& v) { return v.size(); }, c);
}

bool is_double(const Column& c) { return std::holds_alternative<std::vector<double>>(c); }

// One 1-D dataset of the checkpoint, by reference.
std::string data_item(const std::string& h5, const std::string& dataset, const Column& c) {
  return "<DataItem Dimensions=\"" + std::to_string(length(c)) + "\" NumberType=\"" +
         (is_double(c) ? "Float" : "Int") + "\" Precision=\"8\" Format=\"HDF\">" +
         escape_xml(h5 + ":" + dataset) + "</DataItem>";
}

// Number of grains when the group can be drawn: x and y present, float64, equal, non-empty.
// Zero-row grids are left out because the Xdmf2 reader does not accept zero dimensions.
std::optional<std::size_t> drawable_points(const Group& g, const Drawn& d) {
  const auto x = g.columns.find(d.x);
  const auto y = g.columns.find(d.y);
  if (x == g.columns.end() || y == g.columns.end()) return std::nullopt;
  if (!is_double(x->second) || !is_double(y->second)) return std::nullopt;
  const std::size_t n = length(x->second);
  if (n == 0 || length(y->second) != n) return std::nullopt;
  return n;
}

// Number of contacts when i and j are int64 columns of the same, non-zero length.
std::optional<std::size_t> drawable_segments(const Group& g, const Drawn& d) {
  const auto i = g.columns.find(d.i);
  const auto j = g.columns.find(d.j);
  if (i == g.columns.end() || j == g.columns.end()) return std::nullopt;
  if (is_double(i->second) || is_double(j->second)) return std::nullopt;
  const std::size_t n = length(i->second);
  if (n == 0 || length(j->second) != n) return std::nullopt;
  return n;
}

struct GridContext {
  std::string h5;                // reference to the checkpoint, relative to the XMF
  std::optional<double> time;    // simulated time of the snapshot
};

void open_grid(std::ostream& out, const std::string& name, const GridContext& ctx) {
  out << "    <Grid Name=\"" << escape_xml(name) << "\" GridType=\"Uniform\">\n";
  if (ctx.time) out << "      <Time Value=\"" << shortest(*ctx.time) << "\"/>\n";
}

void geometry(std::ostream& out, const Drawn& d, const Group& grains, const GridContext& ctx) {
  out << "      <Geometry GeometryType=\"X_Y\">\n"
      << "        " << data_item(ctx.h5, hdf5_path(d.grains, d.x), grains.columns.at(d.x)) << "\n"
      << "        " << data_item(ctx.h5, hdf5_path(d.grains, d.y), grains.columns.at(d.y)) << "\n"
      << "      </Geometry>\n";
}

// Every column of `g`, the group at `path`, with `rows` entries, except the ones the grid is
// built from.
void attributes(std::ostream& out, const char* path, const Group& g, std::size_t rows,
                const char* center, std::initializer_list<const char*> skip,
                const GridContext& ctx) {
  for (const auto& [name, column] : g.columns) {
    bool structural = false;
    for (const char* s : skip) structural = structural || name == s;
    if (structural || length(column) != rows) continue;
    out << "      <Attribute Name=\"" << escape_xml(name) << "\" AttributeType=\"Scalar\" Center=\""
        << center << "\">\n";
    // The column's unit as XDMF's key-value element, which the format allows inside any
    // element (docs/CHECKPOINT.md, "Viewing in ParaView").
    if (const auto unit = g.units.find(name); unit != g.units.end())
      out << "        <Information Name=\"units\" Value=\"" << escape_xml(unit->second) << "\"/>\n";
    out << "        " << data_item(ctx.h5, hdf5_path(path, name), column) << "\n"
        << "      </Attribute>\n";
  }
}

void grains_grid(std::ostream& out, const Drawn& d, const Group& grains, std::size_t n, const GridContext& ctx) {
  open_grid(out, d.grains, ctx);
  out << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\"/>\n";
  geometry(out, d, grains, ctx);
  attributes(out, d.grains, grains, n, "Node", {d.x, d.y}, ctx);
  out << "    </Grid>\n";
}

void contacts_grid(std::ostream& out, const Drawn& d, const Group& contacts, std::size_t n, const Group& grains,
                   const GridContext& ctx) {
  open_grid(out, d.contacts, ctx);
  out << "      <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"2\">\n"
      << "        <DataItem ItemType=\"Function\" Function=\"JOIN($0, $1)\" Dimensions=\"" << n
      << " 2\" NumberType=\"Int\" Precision=\"8\">\n"
      << "          " << data_item(ctx.h5, hdf5_path(d.contacts, d.i), contacts.columns.at(d.i)) << "\n"
      << "          " << data_item(ctx.h5, hdf5_path(d.contacts, d.j), contacts.columns.at(d.j)) << "\n"
      << "        </DataItem>\n"
      << "      </Topology>\n";
  geometry(out, d, grains, ctx);
  attributes(out, d.contacts, contacts, n, "Cell", {d.i, d.j}, ctx);
  out << "    </Grid>\n";
}

// The checkpoint's time labels every grid, peak included (its own time is /peak/time):
// one time per file is what lets ParaView play a cycle-*.xmf series in order.
std::optional<double> time_of(const Checkpoint& c) {
  const auto t = c.root.find(names::root::time);
  if (t == c.root.end() || !std::holds_alternative<double>(t->second)) return std::nullopt;
  return std::get<double>(t->second);
}

std::string render(const Checkpoint& c, const std::string& h5) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" ?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<!-- Written by granular-solids beside " << escape_xml(h5)
      << "; open with ParaView's \"XDMF Reader\" (docs/CHECKPOINT.md). -->\n"
      << "<Xdmf Version=\"2.0\">\n"
      << "  <Domain>\n";
  for (const Drawn& d : kDrawn) {
    const auto grains = c.groups.find(d.grains);
    if (grains == c.groups.end()) continue;
    const auto n = drawable_points(grains->second, d);
    if (!n) continue;
    const GridContext ctx{h5, time_of(c)};
    grains_grid(out, d, grains->second, *n, ctx);
    const auto contacts = c.groups.find(d.contacts);
    if (contacts == c.groups.end()) continue;
    if (const auto m = drawable_segments(contacts->second, d))
      contacts_grid(out, d, contacts->second, *m, grains->second, ctx);
  }
  out << "  </Domain>\n"
      << "</Xdmf>\n";
  return out.str();
}

// The checkpoint as seen from the XMF's directory, so that the pair can be moved together.
std::string reference_to(const fs::path& h5, const fs::path& xmf) {
  const fs::path from = fs::absolute(xmf).lexically_normal().parent_path();
  const fs::path rel = fs::absolute(h5).lexically_normal().lexically_relative(from);
  return rel.empty() ? h5.filename().string() : rel.generic_string();
}

}  // namespace

std::string xdmf_text(const Checkpoint& c, const fs::path& h5, const fs::path& xmf) {
  return render(c, reference_to(h5, xmf));
}

}  // namespace gs::ckpt
