#pragma once
// VTK XML files for ParaView (docs/CHECKPOINT.md, "Frames inside a cycle"): an unstructured
// grid (.vtu) in the appended-raw encoding, and a time series of them (.pvd). They open in
// ParaView's own VTK readers, which need neither XDMF nor HDF5, and need no compression
// library to write. Nothing here knows the engine or the checkpoint schema.
#include <cstdint>
#include <string>
#include <vector>

namespace gs::ckpt::vtk {

// One point or cell array: `components` values per tuple, tuple after tuple.
struct Array {
  std::string name;
  int components = 1;
  std::vector<double> values;
  std::string unit;  // written as the DataArray's `units` attribute, which VTK readers skip
};

// An unstructured grid of vertex cells (one point each) and/or line cells (two points each).
struct Grid {
  std::vector<double> points;              // x y z per point [m]
  std::vector<std::int64_t> connectivity;  // point indices of the cells, cell after cell
  std::vector<std::int64_t> offsets;       // end of each cell in connectivity
  std::vector<std::uint8_t> types;         // VTK cell types: kVertex, kLine
  std::vector<Array> point_data, cell_data;

  std::size_t point_count() const { return points.size() / 3; }
  // Appends a cell of type `type` over the given points.
  void add_cell(std::uint8_t type, std::initializer_list<std::int64_t> nodes);
};

inline constexpr std::uint8_t kVertex = 1;  // VTK_VERTEX
inline constexpr std::uint8_t kLine = 3;    // VTK_LINE

// The .vtu file's bytes: XML header, then every array raw (little-endian, each preceded by its
// byte count as UInt64) in the appended section. Throws std::invalid_argument when an array's
// length does not match the grid's points or cells.
std::string render_vtu(const Grid& g);

// One entry of a .pvd collection: file (relative to the .pvd) at `time`, as part `part` of that
// time step (ParaView makes one block per part) named `name`.
struct DataSet {
  double time = 0;
  int part = 0;
  std::string name, file;
};
std::string render_pvd(const std::vector<DataSet>& sets);

}  // namespace gs::ckpt::vtk
