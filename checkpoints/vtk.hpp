#pragma once
// VTK XML files for ParaView (docs/CHECKPOINT.md, "Frames inside a cycle"): an unstructured
// grid (.vtu) in the appended-raw encoding, and a time series of them (.pvd). They open in
// ParaView's own VTK readers, which need neither XDMF nor HDF5, and need no compression
// library to write. Nothing here knows the engine or the checkpoint schema.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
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

namespace gs::ckpt {

struct Checkpoint;

// The checkpoint's VTK sidecar beside `h5` (cycle-NNNN.h5): cycle-NNNN.pvd, one time step (the
// checkpoint's time) of up to four parts, state/grains, state/contacts, peak/grains and
// peak/contacts, each a cycle-NNNN-PART.vtu (grains as vertices with their columns as point
// arrays, velocity and force as vectors; contacts as segments split at the periodic seam):
// the XDMF sidecar's view for readers that do not take XDMF. Rendered from the checkpoint in
// memory (the runner does it before the checkpoint moves to its writer), as the files' paths
// and bytes, the .pvd last: written in this order with write_text_durably, the .pvd names
// only files that are on disk.
std::vector<std::pair<std::filesystem::path, std::string>> checkpoint_vtk(const Checkpoint& c,
                                                                          const std::filesystem::path& h5);

// The VTK sidecar of the checkpoint file h5 written into dir (created; empty: beside h5), for
// a checkpoint written without it (output.checkpoint_vtk = false) or by an older version:
// `granular-sim export --vtk`. Returns the .pvd's path. Throws CheckpointError naming h5 if it
// is not a checkpoint.
std::filesystem::path write_checkpoint_vtk(const std::filesystem::path& h5, const std::filesystem::path& dir = {});

}  // namespace gs::ckpt
