// The sweep's results table (analyzer/results_table.hpp, docs/SWEEP.md "The results table"):
// the schema against a real run's analysis, the row round trip (row -> report_from_row ->
// aggregate equals aggregate of the runs' own analyses), the atomic append (a second writer
// waits for the lock, a crash between the temporary and the rename leaves the old table, a
// point is not added twice, a header of another layout and a malformed row are refused with
// the file and line), which rows are a design's points (the identity digest, the text forms of
// their run.toml), the sweep manifest read as strict JSON (integers exact, NaN and bad escapes
// refused with the file and line), a sweep resumed from its table without its run directories,
// the Slurm and MPI modes appending concurrently, and the ensemble from the table alone.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "analyzer/analyze.hpp"
#include "analyzer/ensemble.hpp"
#include "analyzer/output.hpp"
#include "analyzer/results_table.hpp"
#include "analyzer/run_data.hpp"
#include "sweep/design.hpp"
#include "sweep/results.hpp"
#include "tests/shell_fixture.hpp"

namespace fs = std::filesystem;
using namespace gs::analysis;

namespace {

using gs::test::Result;
using gs::test::shell;

std::string sweep_bin() { return std::string(GS_BINARY_DIR) + "/sweep/granular-sweep"; }
std::string analyze_bin() { return std::string(GS_BINARY_DIR) + "/analyzer/granular-analyze"; }
Result sweep(const std::string& args, const std::string& env = "") { return shell(env + " " + sweep_bin() + " " + args); }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gs-results-table-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_text(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Points of 60 grains, 2 or 3 cycles each (the tolerance lets some loops become stationary at
// cycle 2 or 3 and not others): well under a second per point.
fs::path tiny_design(const fs::path& dir, const std::string& deltas, const std::string& mus, int packings,
                     int max_cycles = 3) {
  const fs::path f = dir / "tiny.toml";
  std::ofstream(f) << "[sweep]\nname = \"tiny\"\npackings = " << packings << "\n[sweep.parameters]\n"
                   << "\"packing.polydispersity\" = [" << deltas << "]\n\"contact.friction\" = [" << mus << "]\n"
                   << "[packing]\ngrains = 60\nwidth = 15.0\nheight = 30.0\n"
                      "[compaction]\nwall_speed = 10.0\nrelax_max_time = 0.003\n"
                      "[loading]\ninertial_number = 1e-2\nsamples_per_branch = 20\nmax_cycles = "
                   << max_cycles << "\nmin_cycles = 2\nstationarity = \"loop_distance\"\nloop_tolerance = 0.012\n";
  return f;
}

// A layout and a row of it without a run: the analysis empty (every scalar and curve cell
// missing), the facts made up. Enough for the append protocol.
TableLayout small_layout(std::int64_t cycles = 3) { return TableLayout{{{"delta", "packing.polydispersity", "1"}}, cycles, 21}; }

Row synthetic_row(const TableLayout& layout, const std::string& point, const std::string& config = "config") {
  RunFacts f;
  f.point = point;
  f.index = 0;
  f.seed = 1;
  f.axis_values = {"0.3"};
  f.config_digest = text_digest(config);
  f.checkpoint = "cycle-0003.h5";
  f.checkpoint_digest = text_digest("checkpoint");
  f.cycles = 3;
  f.steps = 1000;
  f.finish_reason = "limit_cycle";
  f.stationary_cycle = 3;
  f.producer = "test";
  return make_row(layout, f, Report{});
}

std::size_t column_of(const TableLayout& layout, const std::string& name) {
  const auto cols = table_columns(layout);
  for (std::size_t c = 0; c < cols.size(); ++c)
    if (cols[c].name == name) return c;
  throw std::runtime_error("no column " + name);
}

std::string csv(const Row& row) {
  std::string line;
  for (std::size_t k = 0; k < row.size(); ++k) line += (k ? "," : "") + row[k];
  return line + "\n";
}

// Each finished run of DIR/runs analysed in-process as granular-sweep does, with its
// stationary flag from its journal.
std::vector<RunAnalysis> analyses_of_runs(const fs::path& sweep_dir) {
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(sweep_dir / "runs")) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  std::vector<RunAnalysis> out;
  for (const fs::path& d : dirs) {
    const RunData run = load_run(d);
    RunFacts f;
    read_run_facts(d, f);
    out.emplace_back(d.filename().string(), analyze_run(run, choose_cycle(run, "last"), AnalyzeOptions{}),
                     f.finish_reason == "limit_cycle");
  }
  return out;
}

// The table's rows in the order of `names` (the table is in finishing order).
std::vector<RunAnalysis> in_order(std::vector<RunAnalysis> runs, const std::vector<RunAnalysis>& like) {
  std::vector<RunAnalysis> out;
  for (const RunAnalysis& l : like)
    for (RunAnalysis& r : runs)
      if (r.name == l.name) out.push_back(r);
  return out;
}

bool is_curve_table(const std::string& t) {
  return t == "ensemble/fn_by_length" || t == "ensemble/orientation" || t == "ensemble/convergence";
}

// The tolerance a column of the ensemble is held to: the scalars are stored to 11 digits, the
// figures' curves to 4 and the loading branch (K_at_stress) to 5; counts, keys and bins exactly.
double tolerance(const std::string& table, const std::string& column) {
  static const std::set<std::string> exact = {"delta", "mu", "runs", "runs_stationary", "stationary", "contacts",
                                              "cycle", "class", "phi_deg", "l_over_2rav", "distinct_x", "run"};
  if (exact.count(column)) return 0;
  if (is_curve_table(table)) return 1e-3;
  if (column.find("K_at_stress") != std::string::npos || table.find("/K_at_stress") != std::string::npos) return 1e-4;
  return 1e-9;
}

// The scale a column's error is measured against: a standard deviation or error against its
// quantity's mean (they are small differences of values stored to 11 digits), a trend's
// slope and intercept against each other, anything else against its own largest value.
double scale(const Table& t, const std::string& table, std::size_t c) {
  const auto largest = [&](const std::string& name) {
    double m = 0;
    for (std::size_t k = 0; k < t.names.size(); ++k)
      if (t.names[k] == name)
        for (const double v : t.columns[k])
          if (std::isfinite(v)) m = std::max(m, std::abs(v));
    return m;
  };
  const std::string& name = t.names[c];
  for (const char* suffix : {"_std", "_sem"})
    if (name.size() > 4 && name.compare(name.size() - 4, 4, suffix) == 0 && !is_curve_table(table))
      return std::max(largest(name.substr(0, name.size() - 4) + "_mean"), largest(name));
  if (table.find("/trend_") != std::string::npos) return std::max({largest("slope"), largest("intercept"), largest(name)});
  return largest(name);
}

// Bit for bit, NaN equal to NaN.
bool same_columns(const Table& a, const Table& b) {
  if (a.names != b.names || a.columns.size() != b.columns.size()) return false;
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    if (a.columns[c].size() != b.columns[c].size()) return false;
    for (std::size_t k = 0; k < a.columns[c].size(); ++k)
      if (!(a.columns[c][k] == b.columns[c][k] || (std::isnan(a.columns[c][k]) && std::isnan(b.columns[c][k]))))
        return false;
  }
  return true;
}

void expect_same_ensemble(const Report& got, const Report& want) {
  std::set<std::string> a, b;
  for (const auto& [n, t] : got.tables) a.insert(n);
  for (const auto& [n, t] : want.tables) b.insert(n);
  ASSERT_EQ(a, b);
  for (const auto& [name, w] : want.tables) {
    const Table& g = got.tables.at(name);
    ASSERT_EQ(g.names, w.names) << name;
    ASSERT_EQ(g.rows(), w.rows()) << name;
    for (std::size_t c = 0; c < w.names.size(); ++c) {
      const double tol = tolerance(name, w.names[c]) * scale(w, name, c);
      for (std::size_t k = 0; k < w.rows(); ++k) {
        const double x = g.columns[c][k], y = w.columns[c][k];
        if (std::isnan(y)) {
          EXPECT_TRUE(std::isnan(x)) << name << " " << w.names[c] << " row " << k << ": " << x << ", expected NaN";
        } else {
          EXPECT_LE(std::abs(x - y), tol) << name << " " << w.names[c] << " row " << k << ": " << x << " vs " << y;
        }
      }
    }
  }
  EXPECT_NEAR(got.scalars.at("ensemble").at("k_stress").value, want.scalars.at("ensemble").at("k_stress").value,
              1e-9 * want.scalars.at("ensemble").at("k_stress").value);
}

}  // namespace

TEST(ResultsTable, SchemaIsEveryScalarOfARunsAnalysis) {
  const fs::path d = scratch("schema");
  ASSERT_EQ(sweep(tiny_design(d, "0.5", "0.3", 1).string() + " --out " + (d / "s").string()).code, 0);
  const RunData run = load_run(d / "s" / "runs" / "delta0.5_mu0.3_seed1");
  const Report r = analyze_run(run, choose_cycle(run, "last"), AnalyzeOptions{});
  std::map<std::string, ColumnInfo> columns;
  for (const ColumnInfo& c : table_columns(small_layout())) columns[c.name] = c;
  std::size_t scalars = 0;
  for (const auto& [section, m] : r.scalars)
    for (const auto& [name, s] : m) {
      ++scalars;
      const std::string col = section + "." + name;
      ASSERT_TRUE(columns.count(col)) << col << " is not a column of the results table";
      EXPECT_EQ(columns[col].unit, s.unit) << col;
      EXPECT_EQ(columns[col].description, s.meaning) << col;
      EXPECT_EQ(columns.count(col + "_error"), s.error == -1 ? 0u : 1u) << col;
    }
  // The scalar columns are the names with one dot (the curves have two) but their errors.
  std::size_t scalar_columns = 0;
  for (const auto& [name, c] : columns) {
    const bool one_dot = std::count(name.begin(), name.end(), '.') == 1;
    const bool error = name.size() > 6 && name.compare(name.size() - 6, 6, "_error") == 0;
    if (one_dot && !error) ++scalar_columns;
  }
  EXPECT_EQ(scalar_columns, scalars) << "the table has scalar columns the analysis does not produce";
  fs::remove_all(d);
}

TEST(ResultsTable, RowRoundTripGivesTheEnsembleOfTheRunsAndTheTableAloneDoesToo) {
  const fs::path d = scratch("roundtrip");
  const fs::path design = tiny_design(d, "0.3, 0.5", "0.1, 0.3", 2);
  const Result s = sweep(design.string() + " --out " + (d / "s").string());
  ASSERT_EQ(s.code, 0) << s.output;
  const ResultsTable table = read_table(d / "s" / "results.csv");
  ASSERT_EQ(table.rows.size(), 8u);
  const std::vector<RunAnalysis> from_table = analyses_from_table(table);
  const std::vector<RunAnalysis> from_runs = in_order(analyses_of_runs(d / "s"), from_table);
  ASSERT_EQ(from_runs.size(), 8u);
  // Each row's scalars read back to 11 digits, with their units and meanings; errors to 4.
  for (std::size_t r = 0; r < from_runs.size(); ++r) {
    EXPECT_EQ(from_table[r].stationary, from_runs[r].stationary) << from_runs[r].name;
    for (const auto& [section, m] : from_runs[r].report.scalars)
      for (const auto& [name, want] : m) {
        const Scalar& got = from_table[r].report.scalars.at(section).at(name);
        if (std::isnan(want.value)) EXPECT_TRUE(std::isnan(got.value)) << section << "." << name;
        else EXPECT_NEAR(got.value, want.value, 5e-11 * std::abs(want.value)) << section << "." << name;
        EXPECT_EQ(got.unit, want.unit);
        EXPECT_EQ(got.meaning, want.meaning);
        if (want.error >= 0 && std::isfinite(want.error)) EXPECT_NEAR(got.error, want.error, 1e-3 * want.error) << name;
        else EXPECT_LT(got.error, 0) << section << "." << name;
      }
  }
  // The ensemble from the rows equals the ensemble from the runs' own analyses.
  const Report want = aggregate(from_runs);
  expect_same_ensemble(aggregate(from_table), want);
  // Both flags of ensemble/runs and the count per point come through.
  double stationary = 0;
  for (const RunAnalysis& r : from_runs) stationary += *r.stationary ? 1 : 0;
  EXPECT_GT(stationary, 0) << "the fixture should have stationary runs and others (loop_tolerance)";
  EXPECT_LT(stationary, 8) << "the fixture should have stationary runs and others (loop_tolerance)";
  double counted = 0;
  for (const Table& t = want.tables.at("ensemble/points"); const double v : t.columns[3]) counted += v;
  EXPECT_EQ(want.tables.at("ensemble/points").names[3], "runs_stationary");
  EXPECT_EQ(counted, stationary);
  // --k-stress: the branches read at another stress agree too.
  EnsembleOptions at;
  at.k_stress = 0.8 * want.scalars.at("ensemble").at("k_stress").value;
  expect_same_ensemble(aggregate(from_table, at), aggregate(from_runs, at));

  // granular-analyze --sweep-table FILE: the same ensemble with no sweep directory at all;
  // granular-analyze --sweep DIR with the run directories gone: the same again.
  fs::rename(d / "s" / "results.csv", d / "table.csv");
  fs::rename(d / "s" / "results-columns.csv", d / "table-columns.csv");
  const Result t = shell(analyze_bin() + " --sweep-table " + (d / "table.csv").string() + " --no-figures");
  ASSERT_EQ(t.code, 0) << t.output;
  const Report written = read_results_h5(d / "table-analysis" / "results.h5");
  expect_same_ensemble(written, want);
  fs::remove_all(d / "s" / "runs");
  const Result a = shell(analyze_bin() + " --sweep " + (d / "s").string() + " --results " + (d / "table.csv").string() +
                         " --no-figures");
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_NE(a.output.find("8 runs in"), std::string::npos) << a.output;
  const Report again = read_results_h5(d / "s" / "analysis" / "results.h5");
  for (const auto& [name, table] : written.tables) EXPECT_TRUE(same_columns(again.tables.at(name), table)) << name;
  fs::remove_all(d);
}

TEST(ResultsTable, SecondWriterWaitsForTheLock) {
  const fs::path d = scratch("lock");
  const fs::path file = d / "results.csv";
  const TableLayout layout = small_layout();
  ASSERT_EQ(append_row(file, layout, synthetic_row(layout, "a")), Appended::Added);
  const int fd = ::open(lock_path(file).c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    int rc = 3;
    try {
      rc = append_row(file, layout, synthetic_row(layout, "b")) == Appended::Added ? 0 : 1;
    } catch (...) {
      rc = 2;
    }
    std::_Exit(rc);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  int status = 0;
  EXPECT_EQ(::waitpid(child, &status, WNOHANG), 0) << "the second writer did not wait for the lock";
  EXPECT_EQ(read_table(file).rows.size(), 1u);
  ::flock(fd, LOCK_UN);
  ::close(fd);
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  const ResultsTable t = read_table(file);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][0], "b");
  fs::remove_all(d);
}

TEST(ResultsTable, TextCellsWithCommasAndQuotesReadBack) {
  const fs::path d = scratch("quoting");
  const fs::path file = d / "results.csv";
  const TableLayout layout{{{"method", "integrator.method", "-"}}, 3, 21};
  Row row = synthetic_row(layout, "a");
  row[column_of(layout, "method")] = "a, \"quoted\" value";
  row[column_of(layout, "producer")] = "granular-solids 0.1.0, test";
  ASSERT_EQ(append_row(file, layout, row), Appended::Added);
  const ResultsTable t = read_table(file);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0], row);
  EXPECT_EQ(t.layout, layout);
  fs::remove_all(d);
}

TEST(ResultsTable, DuplicatePointIsNotAddedTwiceAndAnotherConfigurationIsRefused) {
  const fs::path d = scratch("duplicate");
  const fs::path file = d / "results.csv";
  const TableLayout layout = small_layout();
  ASSERT_EQ(append_row(file, layout, synthetic_row(layout, "a")), Appended::Added);
  ASSERT_EQ(append_row(file, layout, synthetic_row(layout, "b")), Appended::Added);
  const std::string before = read_text(file);
  EXPECT_EQ(append_row(file, layout, synthetic_row(layout, "a")), Appended::AlreadyPresent);
  EXPECT_EQ(read_text(file), before);
  // Recorded with another digest of the same configuration (its text form): there already.
  EXPECT_EQ(append_row(file, layout, synthetic_row(layout, "a", "identity of a"), {text_digest("config")}),
            Appended::AlreadyPresent);
  EXPECT_EQ(read_text(file), before);
  try {
    append_row(file, layout, synthetic_row(layout, "b", "another configuration"));
    ADD_FAILURE() << "a point recorded with another config_digest was accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ":3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("config_digest"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_text(file), before);
  fs::remove_all(d);
}

// The run.toml of a granular-sim whose parameter table lacked the key `field` (at its default
// here): today's text without the key's line.
std::string without_key(const std::string& toml, const std::string& field) {
  std::istringstream in(toml);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind(field + " = ", 0) != 0) out += line + "\n";
  return out;
}

TEST(ResultsTable, RowsAreTheirPointsByTheirIdentityOrTheTextOfTheirRunToml) {
  namespace sw = gs::sweep;
  const fs::path d = scratch("identity");
  const fs::path file = d / "results.csv";
  const sw::Design design = sw::parse_design(
      "[sweep]\n[sweep.parameters]\n\"packing.polydispersity\" = [0.1, 0.3, 0.5]\n"
      "[packing]\ngrains = 60\nwidth = 15.0\nheight = 30.0\n[loading]\nmax_cycles = 3\nmin_cycles = 3\n",
      d / "design.toml");
  const TableLayout layout = sw::table_layout(design);
  const auto row_of = [&](const sw::Point& p, const std::string& digest) {
    RunFacts f;
    f.point = p.name;
    f.index = p.index;
    f.seed = p.seed;
    f.axis_values = {design.axes[0].values[p.value[0]]};
    f.config_digest = digest;
    f.checkpoint = "cycle-0003.h5";
    f.checkpoint_digest = text_digest("checkpoint");
    f.cycles = 3;
    f.finish_reason = "max_cycles";
    f.producer = "test";
    return make_row(layout, f, Report{});
  };
  const auto write_run_toml = [&](const sw::Point& p, const std::string& text) {
    fs::create_directories(sw::point_dir(d, p));
    std::ofstream(sw::point_dir(d, p) / "run.toml") << text;
  };
  const sw::Point &p0 = design.points[0], &p1 = design.points[1], &p2 = design.points[2];
  // Point 0 by its identity; point 1 by the text of the run.toml this binary writes; point 2 by
  // the run.toml of a granular-sim that had no packing.max_initial_overlap, which its run
  // directory holds.
  const std::string earlier = without_key(p2.config_toml, "max_initial_overlap");
  ASSERT_NE(earlier, p2.config_toml);
  ASSERT_EQ(append_row(file, layout, row_of(p0, p0.config_digest)), Appended::Added);
  ASSERT_EQ(append_row(file, layout, row_of(p1, text_digest(p1.config_toml))), Appended::Added);
  ASSERT_EQ(append_row(file, layout, row_of(p2, text_digest(earlier))), Appended::Added);
  write_run_toml(p2, earlier);
  EXPECT_EQ(sw::recorded_points(design, d, file).size(), 3u);
  const auto refused = [&](const std::string& why) {
    try {
      sw::recorded_points(design, d, file);
      ADD_FAILURE() << why << ": accepted";
    } catch (const sw::SweepError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ":4: point " + p2.name + " is recorded with config_digest"),
                std::string::npos) << why << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(p2.config_digest), std::string::npos) << e.what();
    }
  };
  // Without its run directory the earlier text cannot be recomputed: another design's row for
  // all this binary can tell.
  fs::remove_all(sw::point_dir(d, p2));
  refused("the text form of an earlier run.toml without the run directory");
  // A run.toml of another configuration (other values) in the directory does not make it the point's.
  const std::string other = without_key(p1.config_toml, "max_initial_overlap");
  write_run_toml(p2, other);
  fs::remove(file);
  ASSERT_EQ(append_row(file, layout, row_of(p0, p0.config_digest)), Appended::Added);
  ASSERT_EQ(append_row(file, layout, row_of(p1, p1.config_digest)), Appended::Added);
  ASSERT_EQ(append_row(file, layout, row_of(p2, text_digest(other))), Appended::Added);
  refused("the text form of another configuration's run.toml");
  // Nor does the identity of another configuration.
  fs::remove(file);
  ASSERT_EQ(append_row(file, layout, row_of(p0, p0.config_digest)), Appended::Added);
  ASSERT_EQ(append_row(file, layout, row_of(p1, p1.config_digest)), Appended::Added);
  ASSERT_EQ(append_row(file, layout, row_of(p2, p1.config_digest)), Appended::Added);
  refused("another point's identity");
  fs::remove_all(d);
}

TEST(ResultsTable, HeaderOfAnotherLayoutAndMalformedRowsAreRefusedWithFileAndLine) {
  const fs::path d = scratch("header");
  const fs::path file = d / "results.csv";
  const TableLayout layout = small_layout(3);
  ASSERT_EQ(append_row(file, layout, synthetic_row(layout, "a")), Appended::Added);
  const std::string good = read_text(file);
  // Another design (max_cycles 4): another header.
  try {
    append_row(file, small_layout(4), synthetic_row(small_layout(4), "b"));
    ADD_FAILURE() << "a row of another layout was appended";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ":1:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("per_cycle."), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_text(file), good);
  // A table of another version (a scalar named otherwise, in the table and in its sidecar), and
  // a sidecar that does not go with its table.
  const std::string side = read_text(sidecar_path(file));
  const auto renamed = [](std::string text) {
    text.replace(text.find("modulus.K_peak,"), 15, "modulus.Kpeak,");
    return text;
  };
  std::ofstream(file, std::ios::trunc) << renamed(good);
  std::ofstream(sidecar_path(file), std::ios::trunc) << renamed(side);
  try {
    read_table(file);
    ADD_FAILURE() << "a header of another version was accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ":1: column "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'modulus.Kpeak' where this"), std::string::npos) << e.what();
  }
  std::ofstream(sidecar_path(file), std::ios::trunc) << side;
  try {
    read_table(file);
    ADD_FAILURE() << "a sidecar of another table was accepted";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(sidecar_path(file).string() + ":"), std::string::npos) << e.what();
  }
  // Malformed rows, each named by file and line: a cell that is not a number, "nan", a row of
  // the wrong length, a bad digest.
  const auto refused = [&](Row row, const std::string& what) {
    std::ofstream(file, std::ios::trunc) << good << csv(row);
    try {
      read_table(file);
      ADD_FAILURE() << "accepted a row with " << what;
    } catch (const TableError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ":3:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  Row bad = synthetic_row(layout, "b");
  bad[column_of(layout, "modulus.K_peak")] = "abc";
  refused(bad, "modulus.K_peak");
  bad[column_of(layout, "modulus.K_peak")] = "nan";
  refused(bad, "modulus.K_peak");
  bad = synthetic_row(layout, "b");
  bad.pop_back();
  refused(bad, "fields");
  bad = synthetic_row(layout, "b");
  bad[column_of(layout, "config_digest")] = "xyz";
  refused(bad, "config_digest");
  bad = synthetic_row(layout, "a");
  refused(bad, "already on line 2");
  fs::remove_all(d);
}

// A manifest as granular-sweep writes it, one point, its seed, run_id and axis value as JSON
// text given here.
std::string one_point_manifest(const std::string& seed, const std::string& run_id = "\"0123456789abcdef\"",
                               const std::string& value = "\"0.3\"") {
  return "{\n  \"format\": \"granular-solids-sweep\",\n  \"results_layout\": {\n    \"axes\": [{\"label\": \"delta\", "
         "\"key\": \"packing.polydispersity\", \"unit\": \"1\"}],\n    \"cycles\": 3,\n    \"branch_samples\": 21\n  },\n"
         "  \"points\": [\n    {\n      \"index\": 0,\n      \"name\": \"delta0.3_seed1\",\n      \"seed\": " +
         seed + ",\n      \"run_id\": " + run_id +
         ",\n      \"values\": {\"packing.polydispersity\": " + value + "}\n    }\n  ]\n}\n";
}

TEST(ResultsTable, ManifestSeedsAreExactIntegersAndMalformedJsonIsRefusedNamingTheFile) {
  const fs::path d = scratch("manifest");
  const fs::path file = d / "sweep.json";
  const auto read = [&](const std::string& text) {
    std::ofstream(file, std::ios::trunc) << text;
    return read_manifest(file);
  };
  // Integers above 2^53 are not doubles: 2^53 + 1 and 2^64 - 1 come back as written.
  for (const std::uint64_t seed : {std::uint64_t{9007199254740993u}, std::uint64_t{18446744073709551615u}}) {
    const SweepManifest m = read(one_point_manifest(std::to_string(seed)));
    ASSERT_EQ(m.points.count("delta0.3_seed1"), 1u);
    EXPECT_EQ(m.points.at("delta0.3_seed1").seed, seed);
    ASSERT_TRUE(m.layout);
    EXPECT_EQ(m.layout->cycles, 3);
    EXPECT_EQ(m.layout->branch_samples, 21);
  }
  // Escapes: \u with a surrogate pair is one code point in UTF-8 (U+1F600).
  EXPECT_EQ(read(one_point_manifest("1", "\"a\\u00e9\\ud83d\\ude00\\n\"")).points.at("delta0.3_seed1").run_id,
            "a\xc3\xa9\xf0\x9f\x98\x80\n");
  // Not JSON: a TableError naming the file and the line (the seed is on line 12, the run_id on 13).
  const auto refused = [&](const std::string& text, const std::string& what, int line) {
    try {
      read(text);
      ADD_FAILURE() << "accepted a manifest with " << what;
    } catch (const TableError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ":" + std::to_string(line) + ": JSON: "), std::string::npos)
          << what << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": not a TableError: " << e.what();
    }
  };
  refused(one_point_manifest("NaN"), "a NaN seed", 12);
  refused(one_point_manifest("Infinity"), "an infinite seed", 12);
  refused(one_point_manifest("inf"), "an inf seed", 12);
  refused(one_point_manifest("0x10"), "a hexadecimal seed", 12);
  refused(one_point_manifest("+1"), "a seed with a plus sign", 12);
  refused(one_point_manifest("1", "\"0123\\q\""), "an unknown escape", 13);
  refused(one_point_manifest("1", "\"\\u12g4\""), "a \\u escape with a non-hex digit", 13);
  refused(one_point_manifest("1", "\"\\uzz12\""), "a \\u escape without hex digits", 13);
  refused(one_point_manifest("1", "\"\\ud83d\""), "a high surrogate alone", 13);
  refused(one_point_manifest("1", "\"\\ud83d\\u0041\""), "a high surrogate before a non-surrogate", 13);
  // JSON, but a seed that is not an unsigned integer: the field is named.
  const auto wrong = [&](const std::string& seed) {
    try {
      read(one_point_manifest(seed));
      ADD_FAILURE() << "accepted the seed " << seed;
    } catch (const TableError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ": points[].seed is missing or of the wrong type"),
                std::string::npos) << e.what();
    }
  };
  for (const char* seed : {"-1", "1.5", "18446744073709551616", "\"1\"", "null"}) wrong(seed);
  fs::remove_all(d);
}

TEST(ResultsTable, CrashBetweenTemporaryAndRenameLeavesTheOldTable) {
  const fs::path d = scratch("crash");
  const fs::path design = tiny_design(d, "0.3, 0.5", "0.3", 1);
  const fs::path out = d / "s";
  // The second table write of the process (point 1's row) is killed after FILE.tmp is written
  // and fsynced, before the rename.
  const Result killed = sweep(design.string() + " --out " + out.string(), "GS_FAULT=results.tmp_written:2");
  ASSERT_TRUE(killed.killed) << killed.code << killed.output;
  const ResultsTable old = read_table(out / "results.csv");
  ASSERT_EQ(old.rows.size(), 1u);
  EXPECT_EQ(old.rows[0][0], "delta0.3_mu0.3_seed1");
  // The temporary held the new table in full: the crash came between it and the rename.
  const std::string tmp = read_text(out / "results.csv.tmp");
  EXPECT_EQ(std::count(tmp.begin(), tmp.end(), '\n'), 3);
  // The rerun appends the lost row without running anything again.
  const Result again = sweep(design.string() + " --out " + out.string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("delta0.3_mu0.3_seed1: already finished, skipped (its row is in"), std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find("delta0.5_mu0.3_seed1: already finished, skipped; analysed; row appended"),
            std::string::npos) << again.output;
  EXPECT_EQ(read_table(out / "results.csv").rows.size(), 2u);
  fs::remove_all(d);
}

TEST(ResultsTable, SweepResumedFromTheTableSkipsFinishedPointsWithoutTheirRunDirectories) {
  const fs::path d = scratch("resume");
  const fs::path design = tiny_design(d, "0.3, 0.5", "0.3", 2);  // 4 points
  const fs::path out = d / "s";
  const std::string args = design.string() + " --out " + out.string();
  ASSERT_EQ(sweep(args + " --points 0,1").code, 0);
  ASSERT_EQ(read_table(out / "results.csv").rows.size(), 2u);
  fs::remove_all(out / "runs");
  const Result st = sweep(args + " --status");
  ASSERT_EQ(st.code, 0) << st.output;
  EXPECT_NE(st.output.find("delta0.3_mu0.3_seed1                     finished (table)"), std::string::npos) << st.output;
  EXPECT_NE(st.output.find("delta0.3_mu0.3_seed2                     absent"), std::string::npos) << st.output;
  const Result rest = sweep(args);
  ASSERT_EQ(rest.code, 0) << rest.output;
  EXPECT_NE(rest.output.find("delta0.5_mu0.3_seed1: already finished, skipped (its row is in"), std::string::npos)
      << rest.output;
  EXPECT_NE(rest.output.find("delta0.3_mu0.3_seed2: ran in"), std::string::npos) << rest.output;
  // Only the two new points ran: their directories alone are back.
  std::set<std::string> dirs;
  for (const auto& e : fs::directory_iterator(out / "runs")) dirs.insert(e.path().filename().string());
  EXPECT_EQ(dirs, (std::set<std::string>{"delta0.3_mu0.3_seed2", "delta0.5_mu0.3_seed2"}));
  EXPECT_EQ(read_table(out / "results.csv").rows.size(), 4u);
  // Everything in the table: nothing left to do, and nothing is touched.
  fs::remove_all(out / "runs");
  const Result none = sweep(args);
  EXPECT_EQ(none.code, 0) << none.output;
  EXPECT_NE(none.output.find("nothing left to do"), std::string::npos) << none.output;
  EXPECT_FALSE(fs::exists(out / "runs"));
  // A table of another design (max_cycles 4: another header) is refused before anything runs.
  const fs::path other = d / "other";
  fs::create_directories(other);
  const Result refused = sweep(tiny_design(other, "0.3", "0.3", 1, 4).string() + " --out " + (other / "s").string() +
                               " --results " + (out / "results.csv").string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find((out / "results.csv").string() + ":1:"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(other / "s"));
  fs::remove_all(d);
}

TEST(ResultsTable, SlurmTasksStartedTogetherAppendBothRows) {
  const fs::path d = scratch("slurm");
  const fs::path design = tiny_design(d, "0.3, 0.5", "0.3", 1);
  const std::string args = design.string() + " --out " + (d / "s").string();
  const Result r = shell("(" + sweep_bin() + " " + args + " --task-index 0 & " + sweep_bin() + " " + args +
                         " --task-index 1 & wait)");
  ASSERT_EQ(r.code, 0) << r.output;
  const ResultsTable t = read_table(d / "s" / "results.csv");
  ASSERT_EQ(t.rows.size(), 2u) << r.output;
  EXPECT_TRUE(t.find("delta0.3_mu0.3_seed1") && t.find("delta0.5_mu0.3_seed1"));
  fs::remove_all(d);
}

#ifdef GS_MPIEXEC
TEST(ResultsTable, MpiWorkersAppendTheRowsOfThePointsTheyRan) {
  const fs::path d = scratch("mpi");
  const fs::path design = tiny_design(d, "0.3, 0.5", "0.1, 0.3", 1);
  const Result mpi = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " +
                           std::string(GS_MPIEXEC) + " -n 3 --oversubscribe " + sweep_bin() + " " + design.string() +
                           " --out " + (d / "s").string());
  ASSERT_EQ(mpi.code, 0) << mpi.output;
  EXPECT_EQ(read_table(d / "s" / "results.csv").rows.size(), 4u) << mpi.output;
  const Result again = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " +
                             std::string(GS_MPIEXEC) + " -n 2 --oversubscribe " + sweep_bin() + " " + design.string() +
                             " --out " + (d / "s").string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("nothing left to do"), std::string::npos) << again.output;
  fs::remove_all(d);
}
#endif
