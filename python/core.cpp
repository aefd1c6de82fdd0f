// granular_solids._core: the project's own libraries for Python (pybind11). The configuration
// (gs_config: the parameter table and its messages), the runner (run_new, resume_run: the same
// code as granular-sim run and resume), the checkpoint contract (ckpt::read, the journal, the
// run directory's names) and the analyzer (load_run, analyze_run, the writers). Nothing here
// computes physics or a measure: granular_solids/__init__.py builds the Python API on top.
//
// Long calls release the GIL. A run calls back at every sample with the GIL taken again: for
// the caller's progress function, and to let Python's signal handlers run (Ctrl-C), which stop
// the run cleanly through RunOptions::stop_requested.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "analyzer/analyze.hpp"
#include "app/config_file.hpp"
#include "analyzer/output.hpp"
#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"
#include "checkpoints/checkpoint.hpp"
#include "checkpoints/frames.hpp"
#include "checkpoints/journal.hpp"
#include "checkpoints/names.hpp"
#include "checkpoints/run_directory.hpp"
#include "checkpoints/schema.hpp"
#include "gs/version.hpp"
#include "sim/config.hpp"
#include "sim/generate.hpp"
#include "app/runner.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

// ---- Exceptions: one Python class per C++ error type, each with the CLI's message. ----------

// The Python classes, owned by the module (handles here: nothing to release at exit).
struct ErrorClasses {
  py::handle config, packing, usage, busy, bad_input, checkpoint;
};
ErrorClasses g_errors;

py::handle new_error(py::module_& m, const char* name, py::handle base, const char* doc) {
  py::object cls = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc((std::string("granular_solids.") + name).c_str(), doc, base.ptr(), nullptr));
  if (!cls) throw py::error_already_set();
  m.add_object(name, cls);
  return cls;
}

void register_exceptions(py::module_& m) {
  const py::handle error = new_error(m, "Error", PyExc_Exception,
                                     "Base class of the errors of granular_solids; the message is the command line's.");
  g_errors.config = new_error(m, "ConfigError", error, "A bad configuration: names the file or Config, the key, the value and what was expected.");
  g_errors.packing = new_error(m, "PackingError", error, "A packing file refused: names the file and line.");
  g_errors.usage = new_error(m, "UsageError", error, "Bad usage of a run directory (exists already, not a run, ...).");
  g_errors.busy = new_error(m, "RunBusy", g_errors.usage, "Another process writes the run directory: names it.");
  g_errors.bad_input = new_error(m, "BadInput", error, "A run the analysis cannot take (no such cycle, not a run, ...).");
  g_errors.checkpoint = new_error(m, "CheckpointError", error,
                                  "A checkpoint refused: names the file (attribute file) and the object (attribute object).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const gs::ConfigError& e) {
      PyErr_SetString(g_errors.config.ptr(), e.what());
    } catch (const gs::PackingError& e) {
      PyErr_SetString(g_errors.packing.ptr(), e.what());
    } catch (const gs::RunBusy& e) {
      PyErr_SetString(g_errors.busy.ptr(), e.what());
    } catch (const gs::UsageError& e) {
      PyErr_SetString(g_errors.usage.ptr(), e.what());
    } catch (const gs::analysis::BadInput& e) {
      PyErr_SetString(g_errors.bad_input.ptr(), e.what());
    } catch (const gs::ckpt::CheckpointError& e) {
      py::object exc = g_errors.checkpoint(e.what());
      exc.attr("file") = e.file();
      exc.attr("object") = e.object();
      PyErr_SetObject(g_errors.checkpoint.ptr(), exc.ptr());
    }
  });
}

// ---- HDF5, one caller at a time ------------------------------------------------------------

// Debian's serial HDF5 is not thread-safe: the calls that read or write files here (a run with
// its writer thread, a checkpoint read, an analysis) take turns across Python threads. A
// progress function that reads a checkpoint during its run would call HDF5 beside the run's
// writer thread: refused, naming why.
std::mutex g_hdf5;
std::atomic<std::thread::id> g_hdf5_holder{};

class Hdf5Turn {
 public:
  explicit Hdf5Turn(const char* what) {
    if (g_hdf5_holder.load() == std::this_thread::get_id())
      throw gs::UsageError(std::string(what) + " during a run's progress function: the run's checkpoint writer is "
                           "using HDF5, which is not thread-safe; read the run once run() or resume() has returned");
    py::gil_scoped_release release;  // the holder may need the GIL to get on
    g_hdf5.lock();
    g_hdf5_holder = std::this_thread::get_id();
  }
  ~Hdf5Turn() {
    g_hdf5_holder = std::thread::id{};
    g_hdf5.unlock();
  }
  Hdf5Turn(const Hdf5Turn&) = delete;
  Hdf5Turn& operator=(const Hdf5Turn&) = delete;
};

// ---- Values ----------------------------------------------------------------------------------

py::object attribute_value(const gs::ckpt::Attribute& a) {
  if (const auto* d = std::get_if<double>(&a)) return py::float_(*d);
  if (const auto* i = std::get_if<std::int64_t>(&a)) return py::int_(*i);
  return py::str(std::get<std::string>(a));
}

py::dict attributes(const std::map<std::string, gs::ckpt::Attribute>& attrs) {
  py::dict d;
  for (const auto& [name, value] : attrs) d[py::str(name)] = attribute_value(value);
  return d;
}

// A vector handed to numpy without a copy: the array owns it through a capsule.
template <class T>
py::array_t<T> to_array(std::vector<T>&& v) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(static_cast<py::ssize_t>(owned->size()), owned->data(), free_it);
}

py::object event_value(const gs::ckpt::EventValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return py::int_(*i);
  if (const auto* d = std::get_if<double>(&v)) return py::float_(*d);
  if (const auto* b = std::get_if<bool>(&v)) return py::bool_(*b);
  return py::str(std::get<std::string>(v));
}

// ---- Checkpoints and the journal ------------------------------------------------------------

// The units the file itself gives a group's columns and attributes, by the reader's lookup
// (Group::unit: a dataset's `units`, an attribute's NAME_units companion); a name without one
// (a version-1 file, an int64 or string attribute) is left out.
py::dict stored_units(const gs::ckpt::Group& g) {
  py::dict units;
  for (const auto& [name, column] : g.columns)
    if (std::string u = g.unit(name); !u.empty()) units[py::str(name)] = u;
  for (const auto& [name, value] : g.attributes)
    if (std::string u = g.unit(name); !u.empty()) units[py::str(name)] = u;
  return units;
}

// A verified checkpoint as {"root": {attr: value}, "root_units": {attr: unit}, "groups": {path:
// {"columns": {name: array}, "attributes": {name: value}, "units": {name: unit}}}}; the columns
// are numpy arrays (float64 or int64), the units those stored in the file (stored_units).
py::dict read_checkpoint(const fs::path& file) {
  gs::ckpt::Checkpoint c;
  {
    const Hdf5Turn turn("reading a checkpoint");
    py::gil_scoped_release release;
    c = gs::ckpt::read(file);
  }
  py::dict groups;
  for (auto& [path, g] : c.groups) {
    py::dict columns;
    for (auto& [name, column] : g.columns) {
      if (auto* d = std::get_if<std::vector<double>>(&column)) columns[py::str(name)] = to_array(std::move(*d));
      else columns[py::str(name)] = to_array(std::move(std::get<std::vector<std::int64_t>>(column)));
    }
    py::dict group;
    group["columns"] = columns;
    group["attributes"] = attributes(g.attributes);
    group["units"] = stored_units(g);
    groups[py::str(path)] = group;
  }
  gs::ckpt::Group root;  // the root's attributes as a group, for the same unit lookup
  root.attributes = std::move(c.root);
  py::dict out;
  out["root"] = attributes(root.attributes);
  out["root_units"] = stored_units(root);
  out["groups"] = groups;
  return out;
}

// The schema's unit of every column and attribute (checkpoints/schema.cpp) as {group: {name:
// unit}}, groups and names in the schema's order (docs/CHECKPOINT.md's); "" is the root. Each
// unit is schema_unit's, what a version-1 file, which stores none, means.
py::dict checkpoint_units() {
  py::dict table;
  for (const gs::ckpt::Field& f : gs::ckpt::checkpoint_schema()) {
    py::str group(f.group);
    if (!table.contains(group)) table[group] = py::dict();
    py::dict fields = table[group].cast<py::dict>();
    fields[py::str(f.name)] = gs::ckpt::schema_unit(f.group, f.name);
  }
  return table;
}

// The checkpoint names the Python side spells (checkpoints/names.hpp), as nested submodules
// that read like the C++: names.state.grains.kGroup is names::state::grains::kGroup.
void bind_names(py::module_& m) {
  namespace names = gs::ckpt::names;
  py::module_ n = m.def_submodule("names", "Checkpoint names (checkpoints/names.hpp) the package uses.");
  py::module_ root = n.def_submodule("root");
  root.attr("kGroup") = names::root::kGroup;
  root.attr("cycle") = names::root::cycle;
  root.attr("step") = names::root::step;
  root.attr("time") = names::root::time;
  root.attr("state_digest") = names::root::state_digest;
  root.attr("config") = names::root::config;
  py::module_ state = n.def_submodule("state");
  state.def_submodule("grains").attr("kGroup") = names::state::grains::kGroup;
  state.def_submodule("contacts").attr("kGroup") = names::state::contacts::kGroup;
  state.def_submodule("walls").attr("kGroup") = names::state::walls::kGroup;
  state.def_submodule("protocol").attr("kGroup") = names::state::protocol::kGroup;
  n.def_submodule("samples").attr("kGroup") = names::samples::kGroup;
  py::module_ peak = n.def_submodule("peak");
  peak.attr("kGroup") = names::peak::kGroup;
  peak.attr("cycle") = names::peak::cycle;
  peak.attr("sigma_yy") = names::peak::sigma_yy;
  peak.def_submodule("grains").attr("kGroup") = names::peak::grains::kGroup;
  peak.def_submodule("contacts").attr("kGroup") = names::peak::contacts::kGroup;
  peak.def_submodule("wall_contacts").attr("kGroup") = names::peak::wall_contacts::kGroup;
}

// The journal's events as dicts in the order of the file, each {"seq", "event", "wall_time",
// fields...}; a cut last line is left out and reported in `problem`.
py::tuple read_journal(const fs::path& file) {
  gs::ckpt::JournalRead j;
  {
    py::gil_scoped_release release;
    j = gs::ckpt::read_journal(file);
  }
  py::list events;
  for (const auto& e : j.events) {
    py::dict d;
    for (const auto& [key, value] : e.fields) {
      d[py::str(key)] = event_value(value);
      if (key == "seq") d["event"] = e.type;
    }
    if (!d.contains("event")) d["event"] = e.type;
    events.append(d);
  }
  return py::make_tuple(events, j.truncated_tail, j.problem);
}

py::list list_checkpoints(const fs::path& run_dir) {
  py::list out;
  for (const auto& [cycle, file] : gs::ckpt::list_checkpoints(run_dir)) out.append(py::make_tuple(cycle, file));
  return out;
}

// ---- Runs ------------------------------------------------------------------------------------

// What the run's callback shares with the Python side: the caller's progress function, the
// stop flag, and the Python exception that set it (Ctrl-C's KeyboardInterrupt, or the progress
// function's own), raised again once the run has stopped cleanly.
struct Callback {
  py::object progress;
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> error;

  // On the run's thread, at every sample, without the GIL.
  void operator()(const gs::RunProgress& p) {
    if (stop.load()) return;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {  // a signal handler raised (Ctrl-C: KeyboardInterrupt)
      error.emplace();
      stop = true;
      return;
    }
    if (progress.is_none()) return;
    try {
      progress(p);
    } catch (py::error_already_set& e) {
      error.emplace(std::move(e));
      stop = true;
    }
  }
};

// run_new or resume_run with the GIL released. Returns the runner's code (0 done or stopped by
// max_cycles, 1 run failure); a stop by Ctrl-C or by the progress function raises that
// exception again, with a note saying where the run stopped and how to continue it.
int drive(const std::function<int(const gs::RunOptions&)>& runner, const fs::path& run_dir, int threads,
          std::optional<std::int64_t> max_cycles, py::object progress, bool echo) {
  if (threads < 1 || threads > 1024)
    throw gs::UsageError("threads = " + std::to_string(threads) + ": expected 1 to 1024");
  if (max_cycles && *max_cycles < 0)
    throw gs::UsageError("max_cycles = " + std::to_string(*max_cycles) + ": expected a cycle number >= 0");
  auto cb = std::make_shared<Callback>();
  cb->progress = std::move(progress);
  gs::RunOptions opt;
  opt.threads = threads;
  opt.stop_after_cycle = max_cycles.value_or(-1);
  opt.progress = echo;
  opt.on_progress = [cb](const gs::RunProgress& p) { (*cb)(p); };
  opt.stop_requested = &cb->stop;
  int rc = 0;
  {
    const Hdf5Turn turn("a run");
    py::gil_scoped_release release;
    rc = runner(opt);
  }
  if (rc == gs::kRunInterrupted && cb->error) {
    py::error_already_set e = std::move(*cb->error);
    cb->error.reset();
    py::object value = e.value();
    if (value && py::hasattr(value, "add_note"))
      value.attr("add_note")("granular_solids: the run stopped cleanly; continue it with granular_solids.resume('" +
                             run_dir.string() + "')");
    throw e;
  }
  return rc;
}

// ---- The analysis ----------------------------------------------------------------------------

py::dict report_dict(gs::analysis::Report&& r) {
  py::dict scalars;
  for (const auto& [section, entries] : r.scalars) {
    py::dict s;
    for (const auto& [name, v] : entries)
      s[py::str(name)] = py::make_tuple(v.value, v.error, v.unit, v.meaning);
    scalars[py::str(section)] = s;
  }
  py::dict texts;
  for (const auto& [section, entries] : r.texts) {
    py::dict s;
    for (const auto& [name, v] : entries) s[py::str(name)] = v;
    texts[py::str(section)] = s;
  }
  py::dict tables;
  for (auto& [name, t] : r.tables) {
    py::dict columns;
    for (std::size_t c = 0; c < t.names.size(); ++c) columns[py::str(t.names[c])] = to_array(std::move(t.columns[c]));
    tables[py::str(name)] = py::make_tuple(t.description, columns, t.names, t.units);
  }
  py::dict out;
  out["scalars"] = scalars;
  out["texts"] = texts;
  out["tables"] = tables;
  return out;
}

// The analyzer's analysis of one run (what granular-analyze RUN computes), and the files it
// writes, into `out` when given (summary.json, one CSV per table, results.h5; no figures).
py::dict analyze(const fs::path& run_dir, const std::string& cycle, std::optional<double> tolerance, double fit_lo,
                 double fit_hi, double peak_window, std::optional<fs::path> out) {
  gs::analysis::AnalyzeOptions o;
  o.cycle = cycle;
  o.tolerance = tolerance;
  o.modulus.fit_lo = fit_lo;
  o.modulus.fit_hi = fit_hi;
  o.modulus.peak_strain_fraction = peak_window;
  gs::analysis::Report report;
  {
    const Hdf5Turn turn("an analysis");
    py::gil_scoped_release release;
    gs::analysis::RunData run;
    try {
      run = gs::analysis::load_run(run_dir);
    } catch (const std::invalid_argument& e) {
      throw gs::analysis::BadInput(e.what());  // not a run directory: bad input, as on the command line
    }
    report = gs::analysis::analyze_run(run, gs::analysis::choose_cycle(run, o.cycle), o);
    if (out) {
      gs::analysis::StagedDirectory staged(*out);
      gs::analysis::write_report(report, staged.path());
      staged.commit();
    }
  }
  return report_dict(std::move(report));
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "granular_solids._core: bindings of the project's libraries (use the package granular_solids).";
  m.attr("producer") = std::string(gs::kProducer);
  m.attr("checkpoint_format_version") = gs::ckpt::kFormatVersion;
  m.attr("run_interrupted") = gs::kRunInterrupted;
  register_exceptions(m);

  // The configuration, one key at a time, with the parameter table's messages.
  py::class_<gs::Config>(m, "Config")
      .def(py::init<>(), "The defaults of every key.")
      .def_static("parse", &gs::parse_config, py::arg("text"), py::arg("name"),
                  "TOML text, checked as granular-sim reads a file (name in the messages).")
      .def_static("load", &gs::load_config, py::arg("path"))
      .def("get", [](const gs::Config& c, const std::string& key, const std::string& where) {
             return gs::value_toml(c, key, where);
           }, py::arg("key"), py::arg("where"), "The value of KEY as TOML text.")
      .def("set", [](gs::Config& c, const std::string& key, const std::string& value, const std::string& where) {
             gs::set_value_toml(c, key, value, where);
           }, py::arg("key"), py::arg("value_toml"), py::arg("where"))
      .def("check", [](const gs::Config& c, const std::string& where) { gs::check_config(c, where); },
           py::arg("where"), "The checks across keys.")
      .def("to_toml", &gs::to_toml)
      .def("to_json", &gs::to_json)
      .def("copy", [](const gs::Config& c) { return gs::Config(c); })
      .def("__eq__", [](const gs::Config& a, const gs::Config& b) { return a == b; });

  m.def("parameter_table", [] {
    py::list rows;
    for (const gs::ParameterInfo& p : gs::parameter_table())
      rows.append(py::make_tuple(p.key, p.type, p.unit, p.default_text, p.range, p.meaning));
    return rows;
  }, "(key, type, unit, default, range, meaning) of every key, in the order of docs/CONFIG.md.");
  m.def("sundials_available", &gs::sundials_available);

  py::class_<gs::RunProgress>(m, "Progress", "Where the run is, at a sample.")
      .def_property_readonly("phase", [](const gs::RunProgress& p) { return std::string(p.phase); },
                             "compaction, relaxation, loading or unloading")
      .def_readonly("cycle", &gs::RunProgress::cycle, "the cycle under way (0 before cycling)")
      .def_readonly("step", &gs::RunProgress::step, "time step")
      .def_readonly("eps_yy", &gs::RunProgress::eps_yy, "strain at the last sample [1]")
      .def_readonly("sigma_yy", &gs::RunProgress::sigma_yy, "stress at the last sample [Pa]")
      .def_readonly("fraction", &gs::RunProgress::fraction, "done of the phase or of the cycle [1]")
      .def("__repr__", [](const gs::RunProgress& p) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "Progress(phase='%s', cycle=%lld, step=%lld, eps_yy=%.4g, sigma_yy=%.4g, fraction=%.3f)",
                      p.phase, static_cast<long long>(p.cycle), static_cast<long long>(p.step), p.eps_yy, p.sigma_yy,
                      p.fraction);
        return std::string(buf);
      });

  m.def("run_new", [](const gs::Config& cfg, const fs::path& out, int threads, std::optional<std::int64_t> max_cycles,
                      py::object progress, bool echo) {
    return drive([&](const gs::RunOptions& o) { return gs::run_new(cfg, out, o); }, out, threads, max_cycles,
                 std::move(progress), echo);
  }, py::arg("config"), py::arg("out"), py::arg("threads"), py::arg("max_cycles"), py::arg("progress"), py::arg("echo"));
  m.def("resume_run", [](const fs::path& run_dir, int threads, std::optional<std::int64_t> max_cycles,
                         py::object progress, bool echo) {
    return drive([&](const gs::RunOptions& o) { return gs::resume_run(run_dir, o); }, run_dir, threads, max_cycles,
                 std::move(progress), echo);
  }, py::arg("run_dir"), py::arg("threads"), py::arg("max_cycles"), py::arg("progress"), py::arg("echo"));

  m.def("read_checkpoint", &read_checkpoint, py::arg("file"));
  m.def("checkpoint_units", &checkpoint_units,
        "{group: {name: unit}} of every column and attribute of the schema (checkpoints/schema.cpp).");
  m.attr("units_suffix") = gs::ckpt::kUnitsSuffix;
  bind_names(m);
  m.def("read_journal", &read_journal, py::arg("file"));
  m.def("list_checkpoints", &list_checkpoints, py::arg("run_dir"));
  m.def("checkpoint_path", &gs::ckpt::checkpoint_path, py::arg("run_dir"), py::arg("cycle"));
  m.def("frames_path", &gs::ckpt::frames_path, py::arg("run_dir"), py::arg("cycle"));
  m.attr("frames_format") = gs::ckpt::kFramesFormatName;
  m.attr("run_config_file") = gs::ckpt::kRunConfigFile;
  m.attr("journal_file") = gs::ckpt::kJournalFile;

  m.def("analyze", &analyze, py::arg("run_dir"), py::arg("cycle"), py::arg("tolerance"), py::arg("fit_lo"),
        py::arg("fit_hi"), py::arg("peak_window"), py::arg("out"));
}
