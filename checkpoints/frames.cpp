// The frames files of a cycle (checkpoints/frames.hpp). The HDF5 file follows the checkpoint's
// conventions (docs/CHECKPOINT.md, "File conventions"): the HDF5 1.8 object format, no object
// timestamps (equal frames give equal bytes), float64 and int64 little-endian, a `units`
// attribute on every dataset and NAME_units beside every float64 attribute, from one table
// (kFields). It differs where ParaView needs it to: vectors and points are N x 3 datasets
// (z = 0) and the cells' connectivity is stored, so that the XDMF grids read the datasets as
// they are, with neither JOIN nor an implicit topology, which ParaView 5.11's Xdmf3 readers
// do not take; with these, its XDMF, Xdmf3ReaderS and Xdmf3ReaderT readers all read the file.
#include "checkpoints/frames.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <array>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string_view>
#include <system_error>

#include "checkpoints/durable.hpp"
#include "checkpoints/persist.hpp"
#include "checkpoints/run_directory.hpp"
#include "checkpoints/segments.hpp"
#include "checkpoints/vtk.hpp"
#include "checkpoints/xml_text.hpp"

namespace fs = std::filesystem;

namespace gs::ckpt {
namespace {

// ------------------------------------------------------------------------------------------
// The schema of a frames file.

enum class Kind { Column, Attribute };

struct Field {
  const char* group;  // "/frames/NNNN/grains"; NNNN stands for the frame's number
  const char* name;
  Kind kind;
  const char* type;   // as docs/CHECKPOINT.md spells it
  const char* unit;   // "-" for strings
  const char* meaning;
};

constexpr Field kFields[] = {
    {"/", "format", Kind::Attribute, "string", "-", "always `granular-solids-frames`"},
    {"/", "format_version", Kind::Attribute, "int64", "1", "`1`"},
    {"/", "producer", Kind::Attribute, "string", "-", "program and version that wrote the file"},
    {"/", "run_id", Kind::Attribute, "string", "-", "the run's identifier, as in its checkpoints"},
    {"/", "cycle", Kind::Attribute, "int64", "1", "the cycle K of the file"},
    {"/", "frames_per_branch", Kind::Attribute, "int64", "1", "N (output.frames_per_branch)"},
    {"/", "frames", Kind::Attribute, "int64", "1", "frames in the file, 2N"},
    {"/", "grain_vertices", Kind::Column, "int64", "1",
     "0 .. G-1 (G grains): the grains' vertex cells, which the XDMF grids name"},
    {"/index", "frame", Kind::Column, "int64", "1", "frame number F, 0 .. 2N-1 (group `/frames/F`)"},
    {"/index", "step", Kind::Column, "int64", "1", "time step"},
    {"/index", "time", Kind::Column, "float64", "s", "simulated time"},
    {"/index", "eps_yy", Kind::Column, "float64", "1", "strain, compression positive"},
    {"/index", "sigma_xx", Kind::Column, "float64", "Pa", "stress, compression positive"},
    {"/index", "sigma_yy", Kind::Column, "float64", "Pa", "stress, compression positive"},
    {"/index", "sigma_xy", Kind::Column, "float64", "Pa", "stress, compression positive"},
    {"/index", "phase", Kind::Column, "int64", "1", "1 loading, 2 unloading (as `/samples/phase`)"},
    {"/index", "contacts", Kind::Column, "int64", "1", "rows of the frame's `contacts`"},
    {"/index", "segments", Kind::Column, "int64", "1", "rows of the frame's `segments`"},
    {"/frames/NNNN", "frame", Kind::Attribute, "int64", "1", "F"},
    {"/frames/NNNN", "step", Kind::Attribute, "int64", "1", "time step"},
    {"/frames/NNNN", "time", Kind::Attribute, "float64", "s", "simulated time"},
    {"/frames/NNNN", "eps_yy", Kind::Attribute, "float64", "1", "strain, compression positive"},
    {"/frames/NNNN", "sigma_xx", Kind::Attribute, "float64", "Pa", "stress, compression positive"},
    {"/frames/NNNN", "sigma_yy", Kind::Attribute, "float64", "Pa", "stress, compression positive"},
    {"/frames/NNNN", "sigma_xy", Kind::Attribute, "float64", "Pa", "stress, compression positive"},
    {"/frames/NNNN", "phase", Kind::Attribute, "string", "-", "`loading` or `unloading`"},
    {"/frames/NNNN/grains", "id", Kind::Column, "int64", "1", "stable grain id (rows as in `/state/grains`)"},
    {"/frames/NNNN/grains", "radius", Kind::Column, "float64", "m", "radius"},
    {"/frames/NNNN/grains", "omega", Kind::Column, "float64", "rad/s", "angular velocity"},
    {"/frames/NNNN/grains", "position", Kind::Column, "float64 G x 3", "m", "x, y, 0 (x periodic in [0, width))"},
    {"/frames/NNNN/grains", "velocity", Kind::Column, "float64 G x 3", "m/s", "vx, vy, 0"},
    {"/frames/NNNN/grains", "force", Kind::Column, "float64 G x 3", "N/m", "fx, fy, 0: the total force on the grain"},
    {"/frames/NNNN/contacts", "i", Kind::Column, "int64", "1", "row of grain i (i < j)"},
    {"/frames/NNNN/contacts", "j", Kind::Column, "int64", "1", "row of grain j"},
    {"/frames/NNNN/contacts", "normal_force", Kind::Column, "float64", "N/m", "force on grain i along n (from j to i)"},
    {"/frames/NNNN/contacts", "tangential_force", Kind::Column, "float64", "N/m", "force on grain i along t = (-n_y, n_x)"},
    {"/frames/NNNN/contacts", "overlap", Kind::Column, "float64", "m", "interpenetration (> 0)"},
    {"/frames/NNNN/segments", "points", Kind::Column, "float64 2M x 3", "m",
     "both ends of each segment: grain j's centre to grain i's, or for a contact across the periodic "
     "seam two segments, each from a centre to the seam on its side"},
    {"/frames/NNNN/segments", "connectivity", Kind::Column, "int64 M x 2", "1", "the rows of `points` of each segment"},
    {"/frames/NNNN/segments", "contact", Kind::Column, "int64", "1", "the row of `contacts` each segment draws"},
    {"/frames/NNNN/segments", "normal_force", Kind::Column, "float64", "N/m", "its contact's, for colouring"},
    {"/frames/NNNN/segments", "tangential_force", Kind::Column, "float64", "N/m", "its contact's"},
    {"/frames/NNNN/walls", "width", Kind::Attribute, "float64", "m", "box period in x"},
    {"/frames/NNNN/walls", "y_bottom", Kind::Attribute, "float64", "m", "bottom wall"},
    {"/frames/NNNN/walls", "y_top", Kind::Attribute, "float64", "m", "top wall"},
    {"/frames/NNNN/walls", "v_bottom", Kind::Attribute, "float64", "m/s", "bottom wall's velocity"},
    {"/frames/NNNN/walls", "v_top", Kind::Attribute, "float64", "m/s", "top wall's velocity"},
    {"/frames/NNNN/walls", "force_bottom", Kind::Attribute, "float64", "N/m",
     "normal force of the grains on the bottom wall, compression positive"},
    {"/frames/NNNN/walls", "force_top", Kind::Attribute, "float64", "N/m", "the same on the top wall"},
    {"/frames/NNNN/walls", "points", Kind::Column, "float64 4 x 3", "m", "the bottom wall's ends, then the top's"},
    {"/frames/NNNN/walls", "normal_force", Kind::Column, "float64 2", "N/m",
     "`force_bottom`, `force_top`: the walls' drawn segments' values"},
};

// The unit of a field; a field the table lacks is a programming error, as in label_units.
const char* unit_of(std::string_view group, std::string_view name, Kind kind) {
  for (const Field& f : kFields)
    if (group == f.group && name == f.name && kind == f.kind) return f.unit;
  throw std::logic_error("frames: field " + std::string(group) + "/" + std::string(name) + " is not in kFields");
}

// ------------------------------------------------------------------------------------------
// HDF5, every call checked; messages name the file (the final name the user knows) and object.

class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer c) : id_(id), close_(c) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  herr_t close() {
    const herr_t r = id_ >= 0 ? close_(id_) : 0;
    id_ = -1;
    return r;
  }

 private:
  void reset() {
    if (id_ >= 0) close_(id_);
    id_ = -1;
  }
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

// HDF5 prints its error stack by default; the messages here say what failed instead.
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

struct H5Writer {
  fs::path file;  // the final name, for messages
  Handle f, gcpl, dcpl;

  [[noreturn]] void fail(const std::string& object, const std::string& what) const {
    throw FramesError("frames " + file.string() + ": " + object + ": " + what);
  }
  Handle own(hid_t id, Handle::Closer c, const std::string& object, const char* what) const {
    if (id < 0) fail(object, what);
    return Handle(id, c);
  }
  void ok(herr_t status, const std::string& object, const char* what) const {
    if (status < 0) fail(object, what);
  }

  void create(const fs::path& tmp) {
    Handle fapl = own(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "/", "cannot create property list");
    ok(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "/", "cannot set format bounds");
    Handle fcpl = own(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "/", "cannot create property list");
    ok(H5Pset_obj_track_times(fcpl.get(), false), "/", "cannot disable timestamps");
    gcpl = own(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "/", "cannot create property list");
    ok(H5Pset_obj_track_times(gcpl.get(), false), "/", "cannot disable timestamps");
    dcpl = own(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "/", "cannot create property list");
    ok(H5Pset_obj_track_times(dcpl.get(), false), "/", "cannot disable timestamps");
    ok(H5Pset_layout(dcpl.get(), H5D_CONTIGUOUS), "/", "cannot set contiguous layout");
    f = own(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose, "/",
            ("cannot create " + tmp.string()).c_str());
  }

  Handle group(const std::string& path) const {
    return own(H5Gcreate2(f.get(), path.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose, path,
               "cannot create group");
  }

  void string_attribute(hid_t at, const std::string& where, const char* name, const std::string& value) const {
    const std::string label = where + "@" + name;
    Handle type = own(H5Tcopy(H5T_C_S1), H5Tclose, label, "cannot create string type");
    ok(H5Tset_size(type.get(), H5T_VARIABLE), label, "cannot create string type");
    ok(H5Tset_cset(type.get(), H5T_CSET_UTF8), label, "cannot create string type");
    Handle space = own(H5Screate(H5S_SCALAR), H5Sclose, label, "cannot create dataspace");
    Handle a = own(H5Acreate2(at, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, label,
                   "cannot create attribute");
    const char* text = value.c_str();
    ok(H5Awrite(a.get(), type.get(), &text), label, "cannot write attribute");
  }

  // A schema attribute of the object at `group` (the schema's name of it): float64 with its
  // NAME_units, int64, or string.
  template <class T>
  void attribute(hid_t at, const std::string& where, std::string_view schema_group, const char* name,
                 const T& value) const {
    const char* unit = unit_of(schema_group, name, Kind::Attribute);
    if constexpr (std::is_same_v<T, std::string>) {
      string_attribute(at, where, name, value);
    } else {
      const std::string label = where + "@" + name;
      constexpr bool real = std::is_same_v<T, double>;
      Handle space = own(H5Screate(H5S_SCALAR), H5Sclose, label, "cannot create dataspace");
      Handle a = own(H5Acreate2(at, name, real ? H5T_IEEE_F64LE : H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                                H5P_DEFAULT),
                     H5Aclose, label, "cannot create attribute");
      ok(H5Awrite(a.get(), real ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, &value), label, "cannot write attribute");
      if constexpr (real) string_attribute(at, where, (std::string(name) + "_units").c_str(), unit);
    }
  }

  // A rows x columns dataset (1-D when columns is 1) with its `units`.
  template <class T>
  void dataset(hid_t at, const std::string& where, std::string_view schema_group, const char* name,
               const std::vector<T>& v, std::size_t columns = 1) const {
    const std::string label = where + "/" + name;
    const char* unit = unit_of(schema_group, name, Kind::Column);
    constexpr bool real = std::is_same_v<T, double>;
    const hsize_t dims[2] = {static_cast<hsize_t>(v.size() / columns), static_cast<hsize_t>(columns)};
    Handle space = own(H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), H5Sclose, label,
                       "cannot create dataspace");
    Handle d = own(H5Dcreate2(at, name, real ? H5T_IEEE_F64LE : H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                              dcpl.get(), H5P_DEFAULT),
                   H5Dclose, label, "cannot create dataset");
    if (!v.empty())
      ok(H5Dwrite(d.get(), real ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
         label, "cannot write dataset");
    string_attribute(d.get(), label, "units", unit);
  }
};

// ------------------------------------------------------------------------------------------
// Text.

std::string frame_name(std::int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04lld", static_cast<long long>(index));
  return buf;
}

// A frame's three .vtu files, relative to RUN/frames.
std::string vtu_name(const std::string& stem, std::int64_t index, const char* part) {
  return stem + "/frame-" + frame_name(index) + "-" + part + ".vtu";
}

// Written whole under a temporary name and renamed, so a .vtu is never seen half written;
// synced once per cycle, before the .pvd that names the files (finish).
void write_file(const fs::path& file, const std::string& bytes) {
  fs::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      remove_temporary(tmp);
      throw FramesError("frames " + file.string() + ": cannot write " + tmp.string() + ": " + std::strerror(errno));
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    remove_temporary(tmp);
    throw FramesError("frames " + file.string() + ": cannot rename " + tmp.string() + ": " + ec.message());
  }
}

// One XDMF DataItem referring to a dataset of the frames file.
std::string item(const std::string& h5, const std::string& dataset, std::size_t rows, std::size_t columns,
                 bool real) {
  return std::string("<DataItem Dimensions=\"") + std::to_string(rows) +
         (columns > 1 ? " " + std::to_string(columns) : std::string()) + "\" NumberType=\"" +
         (real ? "Float" : "Int") + "\" Precision=\"8\" Format=\"HDF\">" + escape_xml(h5 + ":" + dataset) +
         "</DataItem>";
}

std::string xdmf_attribute(const std::string& h5, const std::string& dataset, const char* name, const char* type,
                           const char* center, std::size_t rows, std::size_t columns, bool real, const char* unit) {
  return std::string("        <Attribute Name=\"") + name + "\" AttributeType=\"" + type + "\" Center=\"" + center +
         "\">\n          <Information Name=\"units\" Value=\"" + escape_xml(unit) + "\"/>\n          " +
         item(h5, dataset, rows, columns, real) + "\n        </Attribute>\n";
}

}  // namespace

// ------------------------------------------------------------------------------------------

struct FramesWriter::Impl {
  FramesInfo info;
  std::mutex* hdf5 = nullptr;
  std::string stem;   // "cycle-0003"
  fs::path dir;       // RUN/frames
  fs::path h5, tmp;
  H5Writer w;
  std::string xmf_frames;            // the temporal collection's children, frame after frame
  std::vector<vtk::DataSet> pvd;
  std::int64_t grains = -1;
  struct Row {
    std::int64_t frame, step, phase, contacts, segments;
    double time, eps_yy, sigma_xx, sigma_yy, sigma_xy;
  };
  std::vector<Row> rows;
  bool finished = false;  // renamed into place

  // The worker: jobs are frames, and an empty optional for finish().
  std::mutex m;
  std::condition_variable changed;
  std::deque<std::optional<Frame>> jobs;
  bool busy = false, abandon = false;
  std::string error;  // the first failure; later jobs are dropped
  std::thread worker;

  void write(const Frame& f);
  void close();
  void run();
  // The HDF5 part of a job: the file created on first use, under the process's HDF5 lock.
  template <class F>
  void with_hdf5(F&& f) {
    std::unique_lock<std::mutex> lock;
    if (hdf5) lock = std::unique_lock<std::mutex>(*hdf5);
    const QuietHdf5 quiet;
    if (w.f.get() < 0) w.create(tmp);
    f();
  }
};

// A frame copy is ~9 N + 5 C doubles; a few in the queue let the run go on while the worker
// writes, and bound the memory when the disk is slower than the run.
constexpr std::size_t kQueuedFrames = 4;

void FramesWriter::Impl::run() {
  for (;;) {
    std::optional<Frame> job;
    {
      std::unique_lock<std::mutex> lock(m);
      changed.wait(lock, [&] { return abandon || !jobs.empty(); });
      if (abandon) return;
      job = std::move(jobs.front());
      jobs.pop_front();
      busy = true;
    }
    changed.notify_all();  // room in the queue
    std::string failure;
    try {
      if (job) write(*job);
      else close();
    } catch (const std::exception& e) {
      failure = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(m);
      busy = false;
      if (!failure.empty() && error.empty()) {
        error = failure;
        jobs.clear();
      }
    }
    changed.notify_all();
  }
}

FramesWriter::FramesWriter(const fs::path& run_dir, FramesInfo info, std::mutex* hdf5)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.info = std::move(info);
  m.hdf5 = hdf5;
  m.h5 = frames_path(run_dir, m.info.cycle);
  m.dir = m.h5.parent_path();
  m.stem = m.h5.stem().string();
  m.tmp = m.h5;
  m.tmp += ".tmp";
  m.w.file = m.h5;
  // What an earlier attempt at this cycle left is rewritten: first the names that open it,
  // so that no .xmf or .pvd names a file while it is rewritten.
  std::error_code ec;
  for (const char* ext : {".pvd", ".xmf", ".h5"}) fs::remove(fs::path(m.h5).replace_extension(ext), ec);
  fs::remove_all(m.dir / m.stem, ec);
  fs::create_directories(m.dir / m.stem, ec);
  if (ec) throw FramesError("frames " + m.h5.string() + ": cannot create " + (m.dir / m.stem).string() + ": " + ec.message());
  try {
    m.worker = std::thread([&m] { m.run(); });
  } catch (const std::system_error&) {
    // No thread to be had (a process limit): add() and finish() write in place.
  }
}

FramesWriter::~FramesWriter() {
  if (!impl_) return;
  Impl& m = *impl_;
  if (m.worker.joinable()) {
    {
      std::unique_lock<std::mutex> lock(m.m);
      // A finished cycle is completed; an unfinished one is dropped where it stands.
      if (!m.jobs.empty() && !m.jobs.back().has_value()) m.changed.wait(lock, [&] { return m.jobs.empty() && !m.busy; });
      m.abandon = true;
    }
    m.changed.notify_all();
    m.worker.join();
  }
  if (m.finished) return;
  if (m.w.f.get() >= 0) {
    std::unique_lock<std::mutex> lock;
    if (m.hdf5) lock = std::unique_lock<std::mutex>(*m.hdf5);
    const QuietHdf5 quiet;
    m.w.f.close();
  }
  remove_temporary(m.tmp);
}

std::int64_t FramesWriter::cycle() const { return impl_->info.cycle; }

void FramesWriter::add(Frame f) {
  Impl& m = *impl_;
  if (!m.worker.joinable()) return m.write(f);
  std::unique_lock<std::mutex> lock(m.m);
  m.changed.wait(lock, [&] { return m.jobs.size() < kQueuedFrames || !m.error.empty(); });
  if (!m.error.empty()) throw FramesError(m.error);
  m.jobs.emplace_back(std::move(f));
  lock.unlock();
  m.changed.notify_all();
}

void FramesWriter::finish() {
  Impl& m = *impl_;
  if (!m.worker.joinable()) return m.close();
  {
    std::lock_guard<std::mutex> lock(m.m);
    if (!m.error.empty()) throw FramesError(m.error);
    m.jobs.emplace_back(std::nullopt);
  }
  m.changed.notify_all();
}

void FramesWriter::wait() {
  Impl& m = *impl_;
  std::unique_lock<std::mutex> lock(m.m);
  m.changed.wait(lock, [&] { return (m.jobs.empty() && !m.busy) || !m.error.empty(); });
  if (!m.error.empty()) throw FramesError(m.error);
}

void FramesWriter::Impl::write(const Frame& fr) {
  Impl& m = *this;
  const H5Writer& w = m.w;
  const std::size_t n = fr.grains.x.size();
  const Segments seg = contact_segments(fr);
  const std::size_t ms = seg.size();
  // Grains: vectors as N x 3 with z = 0, what XDMF's Vector and XYZ take as they are.
  const Frame::Grains& gr = fr.grains;
  const auto triples = [n](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> v(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      v[3 * k] = a[k];
      v[3 * k + 1] = b[k];
      v[3 * k + 2] = 0.0;
    }
    return v;
  };
  const std::vector<double> position = triples(gr.x, gr.y), velocity = triples(gr.vx, gr.vy),
                            force = triples(gr.fx, gr.fy);
  const Frame::Contacts& c = fr.contacts;
  std::vector<std::int64_t> connectivity(2 * ms);
  std::vector<double> seg_fn(ms), seg_ft(ms);
  for (std::size_t k = 0; k < ms; ++k) {
    connectivity[2 * k] = static_cast<std::int64_t>(2 * k);
    connectivity[2 * k + 1] = static_cast<std::int64_t>(2 * k + 1);
    seg_fn[k] = c.normal_force[static_cast<std::size_t>(seg.contact[k])];
    seg_ft[k] = c.tangential_force[static_cast<std::size_t>(seg.contact[k])];
  }
  const Frame::Walls& wl = fr.walls;
  const std::vector<double> wall_points = {0.0, wl.y_bottom, 0.0, wl.width, wl.y_bottom, 0.0,
                                           0.0, wl.y_top,    0.0, wl.width, wl.y_top,    0.0};
  const std::string name = frame_name(fr.index);
  const std::string where = "/frames/" + name;
  with_hdf5([&] {
  if (m.grains < 0) {
    m.grains = static_cast<std::int64_t>(n);
    std::vector<std::int64_t> vertices(n);
    for (std::size_t k = 0; k < n; ++k) vertices[k] = static_cast<std::int64_t>(k);
    w.dataset(w.f.get(), "", "/", "grain_vertices", vertices);
    Handle frames = w.group("/frames");
  }
  {
    Handle g = w.group(where);
    w.attribute(g.get(), where, "/frames/NNNN", "frame", fr.index);
    w.attribute(g.get(), where, "/frames/NNNN", "step", fr.step);
    w.attribute(g.get(), where, "/frames/NNNN", "time", fr.time);
    w.attribute(g.get(), where, "/frames/NNNN", "eps_yy", fr.eps_yy);
    w.attribute(g.get(), where, "/frames/NNNN", "sigma_xx", fr.sigma_xx);
    w.attribute(g.get(), where, "/frames/NNNN", "sigma_yy", fr.sigma_yy);
    w.attribute(g.get(), where, "/frames/NNNN", "sigma_xy", fr.sigma_xy);
    w.attribute(g.get(), where, "/frames/NNNN", "phase", fr.phase);
  }
  {
    const std::string at = where + "/grains";
    Handle g = w.group(at);
    const char* s = "/frames/NNNN/grains";
    w.dataset(g.get(), at, s, "id", gr.id);
    w.dataset(g.get(), at, s, "radius", gr.radius);
    w.dataset(g.get(), at, s, "omega", gr.omega);
    w.dataset(g.get(), at, s, "position", position, 3);
    w.dataset(g.get(), at, s, "velocity", velocity, 3);
    w.dataset(g.get(), at, s, "force", force, 3);
  }
  {
    const std::string at = where + "/contacts";
    Handle g = w.group(at);
    const char* s = "/frames/NNNN/contacts";
    w.dataset(g.get(), at, s, "i", c.i);
    w.dataset(g.get(), at, s, "j", c.j);
    w.dataset(g.get(), at, s, "normal_force", c.normal_force);
    w.dataset(g.get(), at, s, "tangential_force", c.tangential_force);
    w.dataset(g.get(), at, s, "overlap", c.overlap);
  }
  {
    const std::string at = where + "/segments";
    Handle g = w.group(at);
    const char* s = "/frames/NNNN/segments";
    w.dataset(g.get(), at, s, "points", seg.points, 3);
    w.dataset(g.get(), at, s, "connectivity", connectivity, 2);
    w.dataset(g.get(), at, s, "contact", seg.contact);
    w.dataset(g.get(), at, s, "normal_force", seg_fn);
    w.dataset(g.get(), at, s, "tangential_force", seg_ft);
  }
  {
    const std::string at = where + "/walls";
    Handle g = w.group(at);
    const char* s = "/frames/NNNN/walls";
    w.attribute(g.get(), at, s, "width", wl.width);
    w.attribute(g.get(), at, s, "y_bottom", wl.y_bottom);
    w.attribute(g.get(), at, s, "y_top", wl.y_top);
    w.attribute(g.get(), at, s, "v_bottom", wl.v_bottom);
    w.attribute(g.get(), at, s, "v_top", wl.v_top);
    w.attribute(g.get(), at, s, "force_bottom", wl.force_bottom);
    w.attribute(g.get(), at, s, "force_top", wl.force_top);
    w.dataset(g.get(), at, s, "points", wall_points, 3);
    w.dataset(g.get(), at, s, "normal_force", std::vector<double>{wl.force_bottom, wl.force_top});
  }
  });
  m.rows.push_back({fr.index, fr.step, fr.phase == "loading" ? 1 : 2, static_cast<std::int64_t>(c.i.size()),
                    static_cast<std::int64_t>(ms), fr.time, fr.eps_yy, fr.sigma_xx, fr.sigma_yy, fr.sigma_xy});

  // The XDMF frame: one spatial collection at the frame's time of the three grids. A grid
  // without cells is left out (the Xdmf2 reader does not accept zero dimensions).
  const std::string h5 = m.h5.filename().string();
  std::string x = "    <Grid Name=\"frame-" + name + "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n" +
                  "      <Time Value=\"" + shortest(fr.time) + "\"/>\n";
  if (n > 0) {
    const std::string gp = where + "/grains/";
    x += "      <Grid Name=\"grains\" GridType=\"Uniform\">\n"
         "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(n) +
         "\" NodesPerElement=\"1\">\n          " + item(h5, "/grain_vertices", n, 1, false) +
         "\n        </Topology>\n"
         "        <Geometry GeometryType=\"XYZ\">\n          " + item(h5, gp + "position", n, 3, true) +
         "\n        </Geometry>\n";
    x += xdmf_attribute(h5, gp + "velocity", "velocity", "Vector", "Node", n, 3, true, "m/s");
    x += xdmf_attribute(h5, gp + "force", "force", "Vector", "Node", n, 3, true, "N/m");
    x += xdmf_attribute(h5, gp + "radius", "radius", "Scalar", "Node", n, 1, true, "m");
    x += xdmf_attribute(h5, gp + "omega", "omega", "Scalar", "Node", n, 1, true, "rad/s");
    x += xdmf_attribute(h5, gp + "id", "id", "Scalar", "Node", n, 1, false, "1");
    x += "      </Grid>\n";
  }
  if (ms > 0) {
    const std::string sp = where + "/segments/";
    x += "      <Grid Name=\"contacts\" GridType=\"Uniform\">\n"
         "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + std::to_string(ms) +
         "\" NodesPerElement=\"2\">\n          " + item(h5, sp + "connectivity", ms, 2, false) +
         "\n        </Topology>\n"
         "        <Geometry GeometryType=\"XYZ\">\n          " + item(h5, sp + "points", 2 * ms, 3, true) +
         "\n        </Geometry>\n";
    x += xdmf_attribute(h5, sp + "normal_force", "normal_force", "Scalar", "Cell", ms, 1, true, "N/m");
    x += xdmf_attribute(h5, sp + "tangential_force", "tangential_force", "Scalar", "Cell", ms, 1, true, "N/m");
    x += xdmf_attribute(h5, sp + "contact", "contact", "Scalar", "Cell", ms, 1, false, "1");
    x += "      </Grid>\n";
  }
  x += "      <Grid Name=\"walls\" GridType=\"Uniform\">\n"
       "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"2\" NodesPerElement=\"2\">\n"
       "          <DataItem Dimensions=\"2 2\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">0 1 2 3</DataItem>\n"
       "        </Topology>\n"
       "        <Geometry GeometryType=\"XYZ\">\n          " + item(h5, where + "/walls/points", 4, 3, true) +
       "\n        </Geometry>\n" +
       xdmf_attribute(h5, where + "/walls/normal_force", "normal_force", "Scalar", "Cell", 2, 1, true, "N/m") +
       "      </Grid>\n    </Grid>\n";
  m.xmf_frames += x;

  // The same frame as VTK XML: grains as vertices, contacts as the segments' lines, walls.
  vtk::Grid grains;
  grains.points = position;
  for (std::size_t k = 0; k < n; ++k) grains.add_cell(vtk::kVertex, {static_cast<std::int64_t>(k)});
  grains.point_data = {{"id", 1, std::vector<double>(gr.id.begin(), gr.id.end()), "1"},
                       {"radius", 1, gr.radius, "m"},
                       {"omega", 1, gr.omega, "rad/s"},
                       {"velocity", 3, velocity, "m/s"},
                       {"force", 3, force, "N/m"}};
  vtk::Grid lines;
  lines.points = seg.points;
  for (std::size_t k = 0; k < ms; ++k)
    lines.add_cell(vtk::kLine, {static_cast<std::int64_t>(2 * k), static_cast<std::int64_t>(2 * k + 1)});
  lines.cell_data = {{"normal_force", 1, seg_fn, "N/m"},
                     {"tangential_force", 1, seg_ft, "N/m"},
                     {"contact", 1, std::vector<double>(seg.contact.begin(), seg.contact.end()), "1"}};
  vtk::Grid walls;
  walls.points = wall_points;
  walls.add_cell(vtk::kLine, {0, 1});
  walls.add_cell(vtk::kLine, {2, 3});
  walls.cell_data = {{"normal_force", 1, {wl.force_bottom, wl.force_top}, "N/m"}};
  const std::pair<const char*, const vtk::Grid*> parts[] = {{"grains", &grains}, {"contacts", &lines}, {"walls", &walls}};
  for (int p = 0; p < 3; ++p) {
    const std::string file = vtu_name(m.stem, fr.index, parts[p].first);
    write_file(m.dir / file, vtk::render_vtu(*parts[p].second));
    m.pvd.push_back({fr.time, p, parts[p].first, file});
  }
}

void FramesWriter::Impl::close() {
  Impl& m = *this;
  with_hdf5([&] {
    const H5Writer& w = m.w;
    const hid_t root = w.f.get();
    w.attribute(root, "/", "/", "format", std::string(kFramesFormatName));
    w.attribute(root, "/", "/", "format_version", kFramesFormatVersion);
    w.attribute(root, "/", "/", "producer", m.info.producer);
    w.attribute(root, "/", "/", "run_id", m.info.run_id);
    w.attribute(root, "/", "/", "cycle", m.info.cycle);
    w.attribute(root, "/", "/", "frames_per_branch", m.info.frames_per_branch);
    w.attribute(root, "/", "/", "frames", static_cast<std::int64_t>(m.rows.size()));
    Handle g = w.group("/index");
    const auto column = [&](const char* name, auto get) {
      using T = decltype(get(m.rows.front()));
      std::vector<T> v;
      for (const Impl::Row& r : m.rows) v.push_back(get(r));
      w.dataset(g.get(), "/index", "/index", name, v);
    };
    if (!m.rows.empty()) {
      column("frame", [](const Impl::Row& r) { return r.frame; });
      column("step", [](const Impl::Row& r) { return r.step; });
      column("time", [](const Impl::Row& r) { return r.time; });
      column("eps_yy", [](const Impl::Row& r) { return r.eps_yy; });
      column("sigma_xx", [](const Impl::Row& r) { return r.sigma_xx; });
      column("sigma_yy", [](const Impl::Row& r) { return r.sigma_yy; });
      column("sigma_xy", [](const Impl::Row& r) { return r.sigma_xy; });
      column("phase", [](const Impl::Row& r) { return r.phase; });
      column("contacts", [](const Impl::Row& r) { return r.contacts; });
      column("segments", [](const Impl::Row& r) { return r.segments; });
    }
    g.close();
    m.w.ok(H5Fflush(root, H5F_SCOPE_GLOBAL), "/", "cannot flush");
    m.w.ok(m.w.f.close(), "/", "cannot close");
  });
  // Data before names: the .h5 and the .vtu files are on disk before the .xmf and .pvd that
  // open them exist. One syncfs(2) of the file system that holds them, not an fsync per file:
  // each fsync is a journal commit (ext4: ~2.5 ms), and a cycle of 50 frames per branch has
  // 300 .vtu files.
  const auto sync = [&](const fs::path& p, bool directory) {
    if (sync_path(p, directory) != SyncStep::Done)
      throw FramesError("frames " + m.h5.string() + ": cannot sync " + p.string() + ": " + std::strerror(errno));
  };
  {
    const int fd = ::open(m.tmp.c_str(), O_RDONLY | O_CLOEXEC);
    const int synced = fd < 0 ? -1 : ::syncfs(fd);
    const int saved = errno;
    if (fd >= 0) ::close(fd);
    errno = saved;
    if (synced != 0) throw FramesError("frames " + m.h5.string() + ": cannot sync its file system: " + std::strerror(errno));
  }
  std::error_code ec;
  fs::rename(m.tmp, m.h5, ec);
  if (ec) throw FramesError("frames " + m.h5.string() + ": cannot rename " + m.tmp.string() + ": " + ec.message());
  m.finished = true;
  sync(m.dir, true);

  const std::string xmf =
      "<?xml version=\"1.0\" ?>\n"
      "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<!-- Written by granular-solids: the frames of cycle " + std::to_string(m.info.cycle) + " in " +
      escape_xml(m.h5.filename().string()) + " (docs/CHECKPOINT.md, \"Frames inside a cycle\"). -->\n"
      "<Xdmf Version=\"2.0\">\n  <Domain>\n"
      "  <Grid Name=\"" + m.stem + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" +
      m.xmf_frames + "  </Grid>\n  </Domain>\n</Xdmf>\n";
  try {
    write_text_durably(fs::path(m.h5).replace_extension(".xmf"), xmf);
    write_text_durably(fs::path(m.h5).replace_extension(".pvd"), vtk::render_pvd(m.pvd));
  } catch (const std::runtime_error& e) {
    throw FramesError(std::string("frames ") + e.what());
  }
}

std::string frames_schema_markdown() {
  std::string out = "| Group | Name | Kind | Type | Unit | Meaning |\n|---|---|---|---|---|---|\n";
  for (const Field& f : kFields)
    out += std::string("| `") + f.group + "` | `" + f.name + "` | " +
           (f.kind == Kind::Column ? "dataset" : "attribute") + " | " + f.type + " | " + f.unit + " | " + f.meaning +
           " |\n";
  return out;
}

}  // namespace gs::ckpt

namespace gs::ckpt {

std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace gs::ckpt
