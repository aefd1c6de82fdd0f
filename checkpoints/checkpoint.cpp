// HDF5 checkpoints (docs/CHECKPOINT.md): a Checkpoint written to and read from its HDF5 file,
// and the value types' accessors. Its digest is checkpoints/digest.cpp, its seal
// checkpoints/seal.cpp, the durable writes around it checkpoints/persist.cpp. The C API is
// used directly, behind small RAII handles, so that every failure can be turned into a
// CheckpointError that names the file and the object, and so that the bytes written are fully
// under our control (no timestamps, fixed library-version bounds): equal content gives
// byte-identical files.
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/durable.hpp"

#include "checkpoints/fault.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/seal.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>

namespace gs::ckpt {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Names used in messages

// "/state/grains" + "x" -> "/state/grains/x"; the root is "/".
std::string join_path(const std::string& where, const std::string& name) {
  if (where.empty() || where == "/") return "/" + name;
  return where + "/" + name;
}

std::string dataset_label(const std::string& where, const std::string& name) {
  return "dataset " + join_path(where, name);
}

// Attributes are named like h5dump's -a argument (/state/walls/width), so a message can be
// pasted into `h5dump -a`.
std::string attribute_label(const std::string& where, const std::string& name) {
  return "attribute " + join_path(where, name);
}

const char* type_name(const Column& c) {
  return std::holds_alternative<std::vector<double>>(c) ? "float64" : "int64";
}

const char* type_name(const Attribute& a) {
  if (std::holds_alternative<double>(a)) return "float64";
  if (std::holds_alternative<std::int64_t>(a)) return "int64";
  return "string";
}

// ---------------------------------------------------------------------------------------
// Typed lookups shared by the Group accessors

template <class T>
const T& column_as(const Group& g, const std::string& name, const std::string& where,
                   const char* expected) {
  const auto it = g.columns.find(name);
  if (it == g.columns.end())
    throw CheckpointError("", dataset_label(where, name),
                          std::string("missing (expected a 1-D ") + expected + " column)");
  if (const T* v = std::get_if<T>(&it->second)) return *v;
  throw CheckpointError("", dataset_label(where, name),
                        std::string("expected 1-D ") + expected + ", found 1-D " +
                            type_name(it->second));
}

template <class T>
const T& attribute_as(const Group& g, const std::string& name, const std::string& where,
                      const char* expected) {
  const auto it = g.attributes.find(name);
  if (it == g.attributes.end())
    throw CheckpointError("", attribute_label(where, name),
                          std::string("missing (expected a scalar ") + expected + ")");
  if (const T* v = std::get_if<T>(&it->second)) return *v;
  throw CheckpointError("", attribute_label(where, name),
                        std::string("expected scalar ") + expected + ", found " +
                            type_name(it->second));
}

}  // namespace

// -----------------------------------------------------------------------------------------
// Public value types

const std::vector<double>& Group::doubles(const std::string& name,
                                          const std::string& where) const {
  return column_as<std::vector<double>>(*this, name, where, "float64");
}

const std::vector<std::int64_t>& Group::integers(const std::string& name,
                                                 const std::string& where) const {
  return column_as<std::vector<std::int64_t>>(*this, name, where, "int64");
}

double Group::real(const std::string& name, const std::string& where) const {
  return attribute_as<double>(*this, name, where, "float64");
}

std::int64_t Group::integer(const std::string& name, const std::string& where) const {
  return attribute_as<std::int64_t>(*this, name, where, "int64");
}

const std::string& Group::text(const std::string& name, const std::string& where) const {
  return attribute_as<std::string>(*this, name, where, "string");
}

std::string Group::unit(const std::string& name) const {
  if (columns.count(name)) {
    const auto u = units.find(name);
    return u == units.end() ? std::string() : u->second;
  }
  const auto a = attributes.find(name + kUnitsSuffix);
  if (a == attributes.end()) return {};
  const auto* s = std::get_if<std::string>(&a->second);
  return s ? *s : std::string();
}

const Group& Checkpoint::group(const std::string& path) const {
  const auto it = groups.find(path);
  if (it == groups.end()) throw CheckpointError("", "group /" + path, "missing");
  return it->second;
}

// -----------------------------------------------------------------------------------------
// HDF5 plumbing

namespace {

// Owns one HDF5 identifier and releases it with the matching H5?close function.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      close();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { close(); }

  hid_t get() const { return id_; }

  // Closing a file flushes it, so the file's close status matters and is returned.
  herr_t close() {
    const herr_t status = id_ >= 0 ? closer_(id_) : 0;
    id_ = H5I_INVALID_HID;
    return status;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// HDF5 closes what is still open in an atexit handler. After a write that failed (disk full,
// ulimit -f) the half-closed file left in its tables makes that handler crash (HDF5 1.10), so
// the handler is turned off before the library initialises: every file we open we close
// ourselves, and a failed one is abandoned, which the operating system cleans up.
const bool kNoHdf5Atexit = [] {
  H5dont_atexit();
  return true;
}();

// HDF5 prints its error stack to stderr by default; we report through exceptions instead.
// The previous handler is restored on exit so a host program's own HDF5 settings survive.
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

// The innermost description on HDF5's error stack ("truncated file: eof = ...", "unable
// to open file: ... errno = 2 ..."), which is the most specific one; clears the stack.
std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &reason);
  H5Eclear2(H5E_DEFAULT);
  return reason;
}

// Everything below throws through these, so that each message carries the file name.

struct Site {
  std::string file;  // as shown in messages
  std::uintmax_t file_bytes = 0;  // a dataset claiming more data than this is damaged

  [[noreturn]] void fail(const std::string& object, const std::string& what) const {
    const std::string reason = hdf5_reason();
    throw CheckpointError(file, object, reason.empty() ? what : what + " (HDF5: " + reason + ")");
  }
  Handle own(hid_t id, Handle::Closer closer, const std::string& object,
             const std::string& what) const {
    if (id < 0) fail(object, what);
    return Handle(id, closer);
  }
  void ok(herr_t status, const std::string& object, const std::string& what) const {
    if (status < 0) fail(object, what);
  }
};

// A variable-length UTF-8 string: h5py reads it as str, h5dump prints it plainly.
Handle utf8_string_type(const Site& site, const std::string& object) {
  Handle t = site.own(H5Tcopy(H5T_C_S1), H5Tclose, object, "cannot create string type");
  site.ok(H5Tset_size(t.get(), H5T_VARIABLE), object, "cannot create string type");
  site.ok(H5Tset_cset(t.get(), H5T_CSET_UTF8), object, "cannot create string type");
  return t;
}

// "float64", "int32", "uint64", "string", "compound", ... for messages about foreign files.
std::string describe_type(hid_t type) {
  const std::string bits = std::to_string(8 * H5Tget_size(type));
  switch (H5Tget_class(type)) {
    case H5T_FLOAT: return "float" + bits;
    case H5T_INTEGER: return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + bits;
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    case H5T_ENUM: return "enum";
    case H5T_ARRAY: return "array";
    case H5T_VLEN: return "variable-length sequence";
    case H5T_OPAQUE: return "opaque";
    case H5T_REFERENCE: return "reference";
    case H5T_BITFIELD: return "bitfield";
    default: return "unknown type";
  }
}

bool is_float64(hid_t type) { return H5Tget_class(type) == H5T_FLOAT && H5Tget_size(type) == 8; }
bool is_int64(hid_t type) {
  return H5Tget_class(type) == H5T_INTEGER && H5Tget_size(type) == 8 &&
         H5Tget_sign(type) == H5T_SGN_2;
}

// "state/grains" -> {"state", "grains"}; rejects names HDF5 would read differently.
std::vector<std::string> split_group_path(const std::string& path, const Site& site) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t end = std::min(path.find('/', begin), path.size());
    std::string part = path.substr(begin, end - begin);
    if (part.empty() || part == ".")
      site.fail("group \"" + path + "\"",
                "invalid group path (expected slash-separated names without a leading slash)");
    parts.push_back(std::move(part));
    begin = end + 1;
  }
  return parts;
}

void check_object_name(const std::string& name, const std::string& label, const Site& site) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos)
    site.fail(label, "invalid name (expected a non-empty name without '/')");
}

// -----------------------------------------------------------------------------------------
// Writing

// Creation properties shared by every object of one file. Timestamps off and fixed
// library-version bounds are what make the output a pure function of the content.
struct CreationProperties {
  Handle fapl, fcpl, gcpl, dcpl;
};

// Files up to this size are read in memory: HDF5's core driver reads the whole file in one
// system call at open, instead of the default driver's ~180 small reads of metadata and
// columns (a 1000-grain checkpoint, 360 kB: 2.3 -> 1.3 ms). Larger files (a million grains:
// 290 MB) keep the default driver, so that their image is never held in memory beside the
// columns read from it. Writing stays with the default driver: the core driver's backing store
// writes the same bytes only 0.7 ms faster, the runner writes on a second thread anyway, and
// when that write fails (a full disk, `ulimit -f`) HDF5 1.10 leaks the file's image.
constexpr std::uintmax_t kInMemoryBytes = std::uintmax_t{64} << 20;

// The core driver for reading a file of `bytes` (it allocates the image in one piece).
void use_core_driver(hid_t fapl, std::uintmax_t bytes, const Site& site) {
  site.ok(H5Pset_fapl_core(fapl, static_cast<std::size_t>(std::max<std::uintmax_t>(bytes, 1 << 16)), false), "",
          "cannot select the in-memory file driver");
}

CreationProperties creation_properties(const Site& site) {
  CreationProperties p;
  p.fapl = site.own(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "", "cannot create property list");
  // The 1.8 object format: readable by every HDF5 since 1.8 (h5py, ParaView, MATLAB) and
  // it brings checksummed metadata, so corruption outside the data is detected by HDF5.
  site.ok(H5Pset_libver_bounds(p.fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "",
          "cannot set library version bounds");
  p.fcpl = site.own(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "", "cannot create property list");
  site.ok(H5Pset_obj_track_times(p.fcpl.get(), false), "", "cannot disable timestamps");
  site.ok(H5Pset_userblock(p.fcpl.get(), kSealBytes), "", "cannot reserve the seal block");
  p.gcpl = site.own(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "", "cannot create property list");
  site.ok(H5Pset_obj_track_times(p.gcpl.get(), false), "", "cannot disable timestamps");
  p.dcpl = site.own(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "", "cannot create property list");
  site.ok(H5Pset_obj_track_times(p.dcpl.get(), false), "", "cannot disable timestamps");
  // Contiguous: a column is one run of bytes, which tools and mmap readers like.
  site.ok(H5Pset_layout(p.dcpl.get(), H5D_CONTIGUOUS), "", "cannot set contiguous layout");
  return p;
}

void write_attribute(hid_t loc, const std::string& name, const Attribute& value,
                     const std::string& label, const Site& site) {
  Handle space = site.own(H5Screate(H5S_SCALAR), H5Sclose, label, "cannot create dataspace");
  auto create = [&](hid_t file_type) {
    return site.own(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                               H5P_DEFAULT),
                    H5Aclose, label, "cannot create attribute");
  };
  if (const auto* d = std::get_if<double>(&value)) {
    Handle a = create(H5T_IEEE_F64LE);
    site.ok(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, d), label, "cannot write attribute");
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    Handle a = create(H5T_STD_I64LE);
    site.ok(H5Awrite(a.get(), H5T_NATIVE_INT64, i), label, "cannot write attribute");
  } else {
    const auto& s = std::get<std::string>(value);
    // HDF5 strings end at the first NUL; refusing here keeps file and digest in agreement.
    if (s.find('\0') != std::string::npos) site.fail(label, "string contains a NUL byte");
    Handle type = utf8_string_type(site, label);
    Handle a = create(type.get());
    const char* text = s.c_str();
    site.ok(H5Awrite(a.get(), type.get(), &text), label, "cannot write attribute");
  }
}

void write_attributes(hid_t loc, const std::string& where,
                      const std::map<std::string, Attribute>& attributes, const Site& site) {
  for (const auto& [name, value] : attributes) {
    const std::string label = attribute_label(where, name);
    if (name.empty()) site.fail(label, "invalid name (empty)");
    write_attribute(loc, name, value, label, site);
  }
}

// A column and, when it has one, its unit as the dataset's `units` attribute.
void write_column(hid_t group, const std::string& name, const Column& column, const std::string& label,
                  const std::string* unit, const std::string& unit_label, const CreationProperties& props,
                  const Site& site) {
  std::visit(
      [&](const auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        const hid_t file_type = std::is_same_v<T, double> ? H5T_IEEE_F64LE : H5T_STD_I64LE;
        const hid_t memory_type = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
        const hsize_t dims[1] = {static_cast<hsize_t>(v.size())};
        Handle space = site.own(H5Screate_simple(1, dims, nullptr), H5Sclose, label,
                                "cannot create dataspace");
        Handle d = site.own(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                       props.dcpl.get(), H5P_DEFAULT),
                            H5Dclose, label, "cannot create dataset");
        // An empty column has no storage to write (and HDF5 allocates none).
        if (!v.empty())
          site.ok(H5Dwrite(d.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), label,
                  "cannot write dataset");
        if (unit) write_attribute(d.get(), kUnitsAttribute, *unit, unit_label, site);
      },
      column);
}

// Opens or creates every group along `path`. Parents are created explicitly (not through
// H5Pset_create_intermediate_group) so they too are created without timestamps.
Handle open_or_create_group(hid_t root, const std::string& path,
                            const CreationProperties& props, const Site& site) {
  Handle current;
  hid_t parent = root;
  std::string so_far;
  for (const std::string& part : split_group_path(path, site)) {
    so_far += "/" + part;
    const htri_t exists = H5Lexists(parent, part.c_str(), H5P_DEFAULT);
    site.ok(exists, "group " + so_far, "cannot look up group");
    current = exists > 0
                  ? site.own(H5Gopen2(parent, part.c_str(), H5P_DEFAULT), H5Gclose,
                             "group " + so_far, "cannot open group")
                  : site.own(H5Gcreate2(parent, part.c_str(), H5P_DEFAULT, props.gcpl.get(),
                                        H5P_DEFAULT),
                             H5Gclose, "group " + so_far, "cannot create group");
    parent = current.get();
  }
  return current;
}

void write_group(hid_t root, const std::string& path, const Group& g,
                 const CreationProperties& props, const Site& site) {
  const std::string where = "/" + path;
  Handle group = open_or_create_group(root, path, props, site);
  write_attributes(group.get(), where, g.attributes, site);
  for (const auto& [name, unit] : g.units)
    if (!g.columns.count(name))
      site.fail(dataset_label(where, name), "has a unit (" + unit + ") but no column");
  for (const auto& [name, column] : g.columns) {
    const std::string label = dataset_label(where, name);
    check_object_name(name, label, site);
    const auto unit = g.units.find(name);
    write_column(group.get(), name, column, label, unit == g.units.end() ? nullptr : &unit->second,
                 attribute_label(join_path(where, name), kUnitsAttribute), props, site);
  }
}

// Writes the whole file and closes it, checking the close (which is where HDF5 flushes).
void write_hdf5(const Checkpoint& c, const fs::path& file, const Site& site) {
  const CreationProperties props = creation_properties(site);
  Handle f = site.own(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, props.fcpl.get(), props.fapl.get()),
                      H5Fclose, "", "cannot create temporary file " + file.string());
  {
    Handle root = site.own(H5Gopen2(f.get(), "/", H5P_DEFAULT), H5Gclose, "group /",
                           "cannot open root group");
    write_attributes(root.get(), "/", c.root, site);
    for (const auto& [path, g] : c.groups) write_group(root.get(), path, g, props, site);
  }
  site.ok(H5Fflush(f.get(), H5F_SCOPE_GLOBAL), "", "cannot flush " + file.string());
  site.ok(f.close(), "", "cannot close " + file.string());
}

// -----------------------------------------------------------------------------------------
// POSIX durability: data first, then the name.

[[noreturn]] void fail_errno(const Site& site, const std::string& what) {
  throw CheckpointError(site.file, "", what + ": " + std::strerror(errno));
}

void fsync_path(const fs::path& p, bool directory, const Site& site) {
  switch (sync_path(p, directory)) {
    case SyncStep::Open: fail_errno(site, "cannot open " + p.string() + " to sync it");
    case SyncStep::Sync: fail_errno(site, "cannot sync " + p.string());
    case SyncStep::Done: return;
  }
}

// -----------------------------------------------------------------------------------------
// Reading

// Names of an object's attributes in name order. The HDF5 callback only collects names:
// exceptions must not unwind through HDF5's C frames.
std::vector<std::string> attribute_names(hid_t loc, const std::string& where, const Site& site) {
  std::vector<std::string> names;
  hsize_t index = 0;
  const herr_t status = H5Aiterate2(
      loc, H5_INDEX_NAME, H5_ITER_INC, &index,
      [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
        try {
          static_cast<std::vector<std::string>*>(out)->emplace_back(name);
          return 0;
        } catch (...) {
          return -1;
        }
      },
      &names);
  site.ok(status, "group " + where, "cannot list attributes");
  return names;
}

struct Link {
  std::string name;
  bool hard;
};

std::vector<Link> link_names(hid_t group, const std::string& where, const Site& site) {
  std::vector<Link> links;
  hsize_t index = 0;
  const herr_t status = H5Literate(
      group, H5_INDEX_NAME, H5_ITER_INC, &index,
      [](hid_t, const char* name, const H5L_info_t* info, void* out) -> herr_t {
        try {
          static_cast<std::vector<Link>*>(out)->push_back({name, info->type == H5L_TYPE_HARD});
          return 0;
        } catch (...) {
          return -1;
        }
      },
      &links);
  site.ok(status, "group " + where, "cannot list members");
  return links;
}

std::string read_string_attribute(hid_t attr, hid_t file_type, const std::string& label,
                                  const Site& site) {
  const htri_t variable = H5Tis_variable_str(file_type);
  site.ok(variable, label, "cannot inspect string type");
  if (variable > 0) {
    // Same character set as stored: HDF5 does not convert between ASCII and UTF-8.
    Handle memory = utf8_string_type(site, label);
    site.ok(H5Tset_cset(memory.get(), H5Tget_cset(file_type)), label, "cannot set character set");
    char* text = nullptr;
    site.ok(H5Aread(attr, memory.get(), &text), label, "cannot read attribute");
    std::string s = text ? text : "";
    H5free_memory(text);
    return s;
  }
  // Fixed length (h5py's np.bytes_, many Fortran/C writers): strip the declared padding.
  const std::size_t size = H5Tget_size(file_type);
  if (size > site.file_bytes) site.fail(label, "claims a string longer than the file");
  std::string s(size, '\0');
  Handle memory = site.own(H5Tcopy(file_type), H5Tclose, label, "cannot copy string type");
  if (size > 0) site.ok(H5Aread(attr, memory.get(), s.data()), label, "cannot read attribute");
  if (H5Tget_strpad(file_type) == H5T_STR_SPACEPAD) {
    s.erase(s.find_last_not_of(' ') + 1);
  } else {
    s.erase(std::min(s.find('\0'), s.size()));
  }
  return s;
}

Attribute read_attribute(hid_t loc, const std::string& name, const std::string& label,
                         const Site& site) {
  Handle attr = site.own(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, label,
                         "cannot open attribute");
  Handle space = site.own(H5Aget_space(attr.get()), H5Sclose, label, "cannot read dataspace");
  Handle type = site.own(H5Aget_type(attr.get()), H5Tclose, label, "cannot read type");
  const bool scalar = H5Sget_simple_extent_type(space.get()) == H5S_SCALAR;
  if (scalar && is_float64(type.get())) {
    double d = 0;
    site.ok(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &d), label, "cannot read attribute");
    return d;
  }
  if (scalar && is_int64(type.get())) {
    std::int64_t i = 0;
    site.ok(H5Aread(attr.get(), H5T_NATIVE_INT64, &i), label, "cannot read attribute");
    return i;
  }
  if (scalar && H5Tget_class(type.get()) == H5T_STRING)
    return read_string_attribute(attr.get(), type.get(), label, site);
  site.fail(label, "expected scalar float64, int64 or string, found " +
                       std::string(scalar ? "scalar " : "non-scalar ") + describe_type(type.get()));
}

std::map<std::string, Attribute> read_attributes(hid_t loc, const std::string& where,
                                                 const Site& site) {
  std::map<std::string, Attribute> out;
  for (const std::string& name : attribute_names(loc, where, site))
    out.emplace(name, read_attribute(loc, name, attribute_label(where, name), site));
  return out;
}

std::string describe_shape(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank == 0) return "scalar";
  return std::to_string(rank) + "-D";
}

template <class T>
std::vector<T> read_values(hid_t dataset, hid_t memory_type, std::size_t n,
                           const std::string& label, const Site& site) {
  std::vector<T> v(n);
  if (n > 0)
    site.ok(H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), label,
            "cannot read dataset");
  return v;
}

Column read_column(hid_t dataset, const std::string& label, const Site& site) {
  Handle space = site.own(H5Dget_space(dataset), H5Sclose, label, "cannot read dataspace");
  Handle type = site.own(H5Dget_type(dataset), H5Tclose, label, "cannot read type");
  const bool one_d = H5Sget_simple_extent_ndims(space.get()) == 1;
  if (!one_d || !(is_float64(type.get()) || is_int64(type.get())))
    site.fail(label, "expected 1-D float64 or int64, found " + describe_shape(space.get()) + " " +
                         describe_type(type.get()));
  hsize_t n = 0;
  site.ok(H5Sget_simple_extent_dims(space.get(), &n, nullptr), label, "cannot read dimensions");
  // Contiguous, uncompressed columns cannot hold more bytes than the file: a larger claim
  // is damage, and believing it would allocate whatever the damaged header says.
  if (n > site.file_bytes / 8)
    site.fail(label, "claims " + std::to_string(n) + " values, more than the " + std::to_string(site.file_bytes) +
                         "-byte file can hold");
  if (is_float64(type.get())) return read_values<double>(dataset, H5T_NATIVE_DOUBLE, n, label, site);
  return read_values<std::int64_t>(dataset, H5T_NATIVE_INT64, n, label, site);
}

// A dataset's `units` attribute, when it has one (version 1 files do not); its other
// attributes are not part of the contract and are ignored.
std::optional<std::string> read_unit(hid_t dataset, const std::string& dataset_path, const Site& site) {
  const std::string label = attribute_label(dataset_path, kUnitsAttribute);
  const htri_t exists = H5Aexists(dataset, kUnitsAttribute);
  site.ok(exists, label, "cannot look up attribute");
  if (exists == 0) return std::nullopt;
  Attribute a = read_attribute(dataset, kUnitsAttribute, label, site);
  if (auto* s = std::get_if<std::string>(&a)) return std::move(*s);
  site.fail(label, std::string("expected a string, found ") + type_name(a));
}

// Reads the group at `path` ("" = root) and everything below it into c.groups. A group is
// listed when it holds something or is a leaf; pure parents ("state") are implied by
// their children, which makes read() the inverse of write_atomic().
void read_tree(hid_t group, const std::string& path, Checkpoint& c, const Site& site) {
  const std::string where = "/" + path;
  Group g;
  if (!path.empty()) g.attributes = read_attributes(group, where, site);
  bool has_subgroups = false;
  for (const Link& link : link_names(group, where, site)) {
    const std::string child = join_path(where, link.name);
    if (!link.hard) site.fail("link " + child, "unexpected soft or external link");
    Handle object = site.own(H5Oopen(group, link.name.c_str(), H5P_DEFAULT), H5Oclose,
                             "object " + child, "cannot open");
    switch (H5Iget_type(object.get())) {
      case H5I_GROUP:
        has_subgroups = true;
        read_tree(object.get(), path.empty() ? link.name : path + "/" + link.name, c, site);
        break;
      case H5I_DATASET:
        if (path.empty()) site.fail("dataset " + child, "unexpected at the root (columns live in groups)");
        g.columns.emplace(link.name, read_column(object.get(), "dataset " + child, site));
        if (auto unit = read_unit(object.get(), child, site)) g.units.emplace(link.name, std::move(*unit));
        break;
      default: site.fail("object " + child, "unexpected object (expected a group or a dataset)");
    }
  }
  // A group with content, or a leaf (an empty table); not a bare parent of groups (the digest
  // skips those too: checkpoints/digest.cpp).
  if (!path.empty() && (!g.empty() || !has_subgroups)) c.groups.emplace(path, std::move(g));
}

// The checks that make a file ours and of a version this build understands; run before
// the groups are read so that a foreign file is named as such, not by its first odd dataset.
void check_format(const std::map<std::string, Attribute>& root, const Site& site) {
  const std::string format_label = attribute_label("/", names::root::format);
  const auto format = root.find(names::root::format);
  if (format == root.end())
    site.fail(format_label, std::string("missing: not a ") + kFormatName + " file");
  const auto* name = std::get_if<std::string>(&format->second);
  if (!name || *name != kFormatName)
    site.fail(format_label, std::string("expected \"") + kFormatName + "\", found " +
                                (name ? "\"" + *name + "\"" : type_name(format->second)));
  const std::string version_label = attribute_label("/", names::root::format_version);
  const auto version = root.find(names::root::format_version);
  if (version == root.end()) site.fail(version_label, "missing");
  const auto* v = std::get_if<std::int64_t>(&version->second);
  if (!v) site.fail(version_label, std::string("expected int64, found ") + type_name(version->second));
  if (*v < 1 || *v > kFormatVersion)
    site.fail(version_label, "unsupported format version " + std::to_string(*v) + " (this build reads 1.." +
                                 std::to_string(kFormatVersion) + ")");
}

void check_digest(const Checkpoint& c, const Site& site) {
  const std::string label = attribute_label("/", names::root::state_digest);
  const auto stored = c.root.find(names::root::state_digest);
  if (stored == c.root.end()) site.fail(label, "missing");
  const auto* text = std::get_if<std::string>(&stored->second);
  if (!text) site.fail(label, std::string("expected string, found ") + type_name(stored->second));
  const std::string computed = digest(c);
  if (*text != computed) site.fail(label, "digest mismatch: stored " + *text + ", computed " + computed);
}

// A missing or unreadable file is reported by errno, which says more than HDF5's stack.
void check_readable(const fs::path& path, const Site& site) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail_errno(site, "cannot open");
  ::close(fd);
}

}  // namespace

// -----------------------------------------------------------------------------------------
// Public operations

void write_atomic(Checkpoint c, const fs::path& path) {
  const Site site{path.string()};
  c.root[names::root::format] = std::string(kFormatName);
  c.root[names::root::format_version] = kFormatVersion;
  c.root[names::root::state_digest] = digest(c);  // the digest skips state_digest itself

  fs::path tmp = path;
  tmp += ".tmp";
  const QuietHdf5 quiet;
  try {
    write_hdf5(c, tmp, site);
    write_seal(tmp, site.file);
    fsync_path(tmp, false, site);
    if (fault_point("checkpoint.tmp_written")) die();
    if (::rename(tmp.c_str(), path.c_str()) != 0)
      fail_errno(site, "cannot rename " + tmp.string() + " over it");
  } catch (...) {
    remove_temporary(tmp);
    throw;
  }
  // The rename is durable only once the directory entry is on disk.
  fsync_path(directory_of(path), true, site);
}

void seal(const fs::path& path) {
  const Site site{path.string()};
  write_seal(path, site.file);
  fsync_path(path, false, site);
}

Checkpoint read(const fs::path& path) {
  std::error_code size_error;
  const Site site{path.string(), fs::file_size(path, size_error)};
  const QuietHdf5 quiet;
  check_readable(path, site);
  check_seal(path, site.file);
  Handle fapl = site.own(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "", "cannot create property list");
  if (site.file_bytes <= kInMemoryBytes) use_core_driver(fapl.get(), site.file_bytes, site);
  Handle f = site.own(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose, "",
                      "not a readable HDF5 file");
  Handle root = site.own(H5Gopen2(f.get(), "/", H5P_DEFAULT), H5Gclose, "group /",
                         "cannot open root group");
  Checkpoint c;
  c.root = read_attributes(root.get(), "/", site);
  check_format(c.root, site);
  read_tree(root.get(), "", c, site);
  check_digest(c, site);
  return c;
}

}  // namespace gs::ckpt
