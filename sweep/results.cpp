#include "sweep/results.hpp"

#include <algorithm>

#include "analyzer/analyze.hpp"
#include "analyzer/run_data.hpp"
#include "gs/version.hpp"
#include "sim/config.hpp"

namespace fs = std::filesystem;

namespace gs::sweep {
namespace {

std::string unit_of(const std::string& key) {
  for (const ParameterInfo& p : parameter_table())
    if (p.key == key) return p.unit;
  return "-";
}

// The table's own errors become the sweep's bad-input errors (exit 2).
template <class F>
auto as_sweep_error(F&& f) {
  try {
    return f();
  } catch (const analysis::TableError& e) {
    throw SweepError(e.what());
  }
}

}  // namespace

fs::path results_file(const fs::path& dir, const std::string& option) {
  return option.empty() ? dir / "results.csv" : fs::path(option);
}

analysis::TableLayout table_layout(const Design& d) {
  analysis::TableLayout l;
  for (const Axis& a : d.axes) l.axes.push_back({a.label, a.key, unit_of(a.key)});
  for (const Point& p : d.points) {
    l.cycles = std::max(l.cycles, p.config.loading.max_cycles);
    l.branch_samples = std::max(l.branch_samples, p.config.loading.samples_per_branch + 1);
  }
  return l;
}

bool is_point_digest(const std::string& digest, const Point& p, const fs::path& run_dir) {
  if (digest == p.config_digest || digest == analysis::text_digest(p.config_toml)) return true;
  const auto run_toml = point_run_toml(run_dir, p);
  return run_toml && digest == analysis::text_digest(*run_toml);
}

std::map<std::int64_t, RecordedRun> recorded_points(const Design& d, const fs::path& dir, const fs::path& table) {
  return as_sweep_error([&] {
    const analysis::ResultsTable t = analysis::read_table(table);
    analysis::check_layout(t, table_layout(d));
    std::map<std::int64_t, RecordedRun> out;
    for (const Point& p : d.points) {
      const auto r = t.find(p.name);
      if (!r) continue;
      const std::string& recorded = t.cell(*r, "config_digest");
      if (!is_point_digest(recorded, p, point_dir(dir, p)))
        throw SweepError(table.string() + ":" + std::to_string(t.lines[*r]) + ": point " + p.name +
                         " is recorded with config_digest " + recorded + ", point " + std::to_string(p.index) +
                         " of " + d.file.string() + " has " + p.config_digest +
                         ": the table holds another design's run under this name; use another --results FILE");
      RecordedRun rr;
      rr.cycles = std::stoll(t.cell(*r, "cycles"));
      rr.finish_reason = t.cell(*r, "finish_reason");
      out[p.index] = rr;
    }
    return out;
  });
}

analysis::Appended record_run(const Design& d, const Point& p, const fs::path& dir, const fs::path& table) {
  const fs::path run_dir = point_dir(dir, p);
  const analysis::RunData run = analysis::load_run(run_dir);
  const analysis::Report report = analysis::analyze_run(run, analysis::choose_cycle(run, "last"), analysis::AnalyzeOptions{});
  const analysis::TableLayout layout = table_layout(d);
  analysis::RunFacts f;
  f.point = p.name;
  f.index = p.index;
  f.seed = p.seed;
  for (std::size_t a = 0; a < d.axes.size(); ++a) f.axis_values.push_back(d.axes[a].values[p.value[a]]);
  f.config_digest = p.config_digest;
  f.producer = kProducer;
  // A row of the point recorded in a text form is the same run (the run directory's run.toml is
  // the point's configuration: point_status checked it).
  const std::vector<std::string> text_forms = {analysis::text_digest(p.config_toml), analysis::text_digest(run.config_toml)};
  return as_sweep_error([&] {
    return analysis::append_row(table, layout, analysis::finished_run_row(layout, run_dir, f, run, report), text_forms);
  });
}

}  // namespace gs::sweep
