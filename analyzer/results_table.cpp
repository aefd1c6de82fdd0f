#include "analyzer/results_table.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include "checkpoints/durable.hpp"
#include "checkpoints/fault.hpp"
#include "checkpoints/journal.hpp"
#include "checkpoints/json.hpp"
#include "checkpoints/run_directory.hpp"
#include "gs/version.hpp"

namespace fs = std::filesystem;

namespace gs::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Significant digits, chosen for what each number is read back for. The scalars to 11 digits
// (at most 5e-11 relative), so that an ensemble computed from the table (means, standard
// deviations of values a few per cent apart, trend slopes over a few packings) agrees with the
// one from the runs to ~1e-9 of the quantity; their
// standard errors to 4 digits (an uncertainty of an uncertainty is not wanted). The curves of
// the figures (Fig. 3, Figs. 7-8, the loops' convergence) to 4 digits, the loading branch to 5
// (K_at_stress interpolates it: ~1e-5 relative). A row of the paper's design is then ~5.5 kB,
// 257 scalar cells and 2 x 101 branch cells being most of it.
constexpr int kScalarDigits = 11;
constexpr int kErrorDigits = 4;
constexpr int kCurveDigits = 4;
constexpr int kBranchDigits = 5;
constexpr int kCountDigits = 15;  // contact counts: exact integers (they weight the pooling)

// ---------------------------------------------------------------------------------------
// Cells: numbers and CSV.

// The exponent of printf's form shortened ("1.5e+07" -> "1.5e7", "2e-05" -> "2e-5"): the same
// value to strtod, pandas and Python, three characters fewer on most curve cells.
std::string short_exponent(const std::string& s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::size_t k = e + 1;
  const bool negative = s[k] == '-';
  if (s[k] == '+' || s[k] == '-') ++k;
  while (k + 1 < s.size() && s[k] == '0') ++k;
  return s.substr(0, e) + (negative ? "e-" : "e") + s.substr(k);
}

// `digits` significant digits, the shorter of %g's form and the exponent form without trailing
// zeros (0.000870708 -> 8.70708e-4); whole numbers as they are (1000, not 1e3). NaN is a
// missing value: an empty cell.
std::string number(double v, int digits) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  const std::string g = short_exponent(buf);
  if (v == std::trunc(v) && std::abs(v) < 1e15 && g.find('e') == std::string::npos) return g;
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  std::string e = buf;
  const auto at = e.find('e');
  std::string mantissa = e.substr(0, at);
  if (mantissa.find('.') != std::string::npos) {
    while (mantissa.back() == '0') mantissa.pop_back();
    if (mantissa.back() == '.') mantissa.pop_back();
  }
  e = short_exponent(mantissa + e.substr(at));
  return e.size() < g.size() ? e : g;
}

std::string integer_cell(std::int64_t v) { return std::to_string(v); }

// A number cell: "" is missing (NaN); anything else must parse whole. "nan" is refused: the
// table writes a missing value as an empty cell, so a "nan" is not this program's.
bool parse_number(const std::string& s, double& v) {
  if (s.empty()) {
    v = kNaN;
    return true;
  }
  if (std::isspace(static_cast<unsigned char>(s.front()))) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && !std::isnan(v);
}

bool parse_integer(const std::string& s, std::int64_t& v) {
  if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '-')) return false;
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (errno || end != s.c_str() + s.size()) return false;
  v = x;
  return true;
}

bool is_digest(const std::string& s) {
  if (s.size() != 32) return false;
  for (const char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c)) && !(c >= 'a' && c <= 'f')) return false;
  return true;
}

struct Record {
  std::vector<std::string> fields;
  std::size_t line = 0;  // where it starts
};

// RFC 4180: fields separated by commas, records by newlines (CRLF accepted), quoted fields
// with doubled quotes inside. Blank lines are not records. Errors name the file and line.
class CsvReader {
 public:
  CsvReader(const std::string& text, std::string file) : s_(text), file_(std::move(file)) {}

  std::vector<Record> records() {
    std::vector<Record> out;
    while (i_ < s_.size()) {
      if (at_newline()) {  // a blank line
        newline();
        continue;
      }
      out.push_back(record());
    }
    return out;
  }

 private:
  TableError fail(const std::string& why) const {
    return TableError(file_ + ":" + std::to_string(line_) + ": " + why);
  }
  bool at_newline() const { return s_[i_] == '\n' || (s_[i_] == '\r' && i_ + 1 < s_.size() && s_[i_ + 1] == '\n'); }
  void newline() {
    i_ += s_[i_] == '\r' ? 2 : 1;
    ++line_;
  }
  bool at_field_end() const { return i_ >= s_.size() || s_[i_] == ',' || s_[i_] == '\n' || s_[i_] == '\r'; }

  Record record() {
    Record r;
    r.line = line_;
    for (;;) {
      r.fields.push_back(i_ < s_.size() && s_[i_] == '"' ? quoted() : plain());
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size()) {
        if (!at_newline()) throw fail("a lone carriage return");
        newline();
      }
      return r;
    }
  }

  std::string plain() {
    std::string f;
    while (!at_field_end()) {
      if (s_[i_] == '"') throw fail("a quote inside an unquoted field");
      f += s_[i_++];
    }
    return f;
  }

  std::string quoted() {
    std::string f;
    for (++i_;; ++i_) {
      if (i_ >= s_.size()) throw fail("a quoted field is not closed");
      if (s_[i_] == '"' && i_ + 1 < s_.size() && s_[i_ + 1] == '"') {
        f += '"';
        ++i_;
        continue;
      }
      if (s_[i_] == '"') break;
      if (s_[i_] == '\n') ++line_;
      f += s_[i_];
    }
    ++i_;
    if (!at_field_end()) throw fail("a character after the closing quote of a field");
    return f;
  }

  const std::string& s_;
  std::string file_;
  std::size_t i_ = 0, line_ = 1;
};

std::vector<Record> parse_csv(const std::string& text, const std::string& file) { return CsvReader(text, file).records(); }

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw TableError(file.string() + ": cannot be read");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw TableError(file.string() + ": cannot be read");
  return os.str();
}

// How many header names start with `prefix` (the layout of a table read back).
std::size_t count_prefixed(const std::vector<std::string>& header, const std::string& prefix) {
  std::size_t n = 0;
  for (const std::string& h : header)
    if (h.rfind(prefix, 0) == 0) ++n;
  return n;
}

// ---------------------------------------------------------------------------------------
// Durable writes and the lock.

// FILE.tmp written and fsynced, renamed over FILE, the directory fsynced: a crash leaves the
// old FILE or the new one (the fault point results.tmp_written is the instant in between).
void write_durably(const fs::path& file, const std::string& text, bool fault_point) {
  const fs::path tmp = file.string() + ".tmp";
  const auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ckpt::remove_temporary(tmp);
    return std::runtime_error(tmp.string() + ": cannot " + what + ": " + reason);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw fail("create");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      errno = saved;
      throw fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    throw fail("fsync");
  }
  if (::close(fd) != 0) throw fail("close");
  if (fault_point && ckpt::fault_point("results.tmp_written")) ckpt::die();
  if (::rename(tmp.c_str(), file.c_str()) != 0) throw fail("rename it over " + file.string());
  if (ckpt::sync_path(ckpt::directory_of(file), true) != ckpt::SyncStep::Done)
    throw std::runtime_error(ckpt::directory_of(file).string() + ": cannot fsync the directory after replacing " +
                             file.string() + ": " + std::strerror(errno));
}

// An exclusive advisory lock (flock) on FILE.lock for the lifetime of the object. flock, not
// fcntl: the lock belongs to this open file, so a second lock in the same process (a test,
// two writers in one program) waits like another process would.
class TableLock {
 public:
  explicit TableLock(const fs::path& file) {
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(file.string() + ": cannot open the lock file: " + std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error(file.string() + ": cannot lock: " + reason);
    }
  }
  ~TableLock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  TableLock(const TableLock&) = delete;
  TableLock& operator=(const TableLock&) = delete;

 private:
  int fd_ = -1;
};

// ---------------------------------------------------------------------------------------
// Reading a table.

// The sidecar must describe exactly the table's columns, in order.
void check_sidecar(const std::vector<std::string>& header, const std::vector<Record>& sidecar, const fs::path& file,
                   const fs::path& side) {
  if (sidecar.empty() || sidecar.front().fields != std::vector<std::string>{"column", "unit", "description"})
    throw TableError(side.string() + ":1: expected the header column,unit,description (the sidecar of " + file.string() + ")");
  if (sidecar.size() - 1 != header.size())
    throw TableError(side.string() + ": describes " + std::to_string(sidecar.size() - 1) + " columns, " + file.string() +
                     " has " + std::to_string(header.size()) + ": they do not belong together");
  for (std::size_t k = 0; k < header.size(); ++k)
    if (sidecar[k + 1].fields.size() != 3 || sidecar[k + 1].fields[0] != header[k])
      throw TableError(side.string() + ":" + std::to_string(sidecar[k + 1].line) + ": describes column '" +
                       (sidecar[k + 1].fields.empty() ? std::string() : sidecar[k + 1].fields[0]) + "', column " +
                       std::to_string(k + 1) + " of " + file.string() + " is '" + header[k] + "'");
}

TableError not_this_header(const std::vector<std::string>& header, std::size_t col, const std::string& expected,
                           const fs::path& file) {
  return TableError(file.string() + ":1: column " + std::to_string(col + 1) + " is '" +
                    (col < header.size() ? header[col] : std::string("(none)")) + "' where this " + kProducer +
                    " writes '" + expected +
                    "': the table was written by another version of the analyzer or for another design; write this "
                    "sweep's rows into another file (--results FILE)");
}

// The layout a header and its sidecar describe, if any: the axes are the columns between seed
// and config_digest (their keys and units from the sidecar), the cycles and the branch samples
// are counted. Whether it is one this binary writes is checked_header's question.
TableLayout layout_of_header(const std::vector<std::string>& header, const std::vector<Record>& sidecar,
                             const fs::path& file) {
  const std::vector<std::string> lead = {"point", "index", "seed"};
  for (std::size_t k = 0; k < lead.size(); ++k)
    if (k >= header.size() || header[k] != lead[k]) throw not_this_header(header, k, lead[k], file);
  TableLayout layout;
  for (std::size_t k = lead.size(); k < header.size() && header[k] != "config_digest"; ++k) {
    const std::string& description = sidecar[k + 1].fields[2];
    if (description.rfind(kAxisPrefix, 0) != 0) throw not_this_header(header, k, "config_digest", file);
    const std::string key = description.substr(kAxisPrefix.size(), description.find(':') - kAxisPrefix.size());
    layout.axes.push_back({header[k], key, sidecar[k + 1].fields[1]});
  }
  layout.cycles = static_cast<std::int64_t>(count_prefixed(header, "per_cycle.loop_distance."));
  layout.branch_samples = static_cast<std::int64_t>(count_prefixed(header, "loading_branch.K."));
  return layout;
}

// The table's layout, after checking that its header and the sidecar's units are exactly
// what table_columns() writes for it. Throws TableError naming the file and line otherwise.
TableLayout checked_header(const std::vector<std::string>& header, const std::vector<Record>& sidecar,
                           const fs::path& file, const fs::path& side) {
  check_sidecar(header, sidecar, file, side);
  const TableLayout layout = layout_of_header(header, sidecar, file);
  const std::vector<ColumnInfo> expected = table_columns(layout);
  for (std::size_t c = 0; c < std::max(expected.size(), header.size()); ++c) {
    if (c >= expected.size()) throw not_this_header(header, c, "(no column: the row ends)", file);
    if (c >= header.size() || header[c] != expected[c].name) throw not_this_header(header, c, expected[c].name, file);
    if (sidecar[c + 1].fields[1] != expected[c].unit)
      throw TableError(side.string() + ":" + std::to_string(sidecar[c + 1].line) + ": column '" + header[c] +
                       "' has the unit '" + sidecar[c + 1].fields[1] + "', this " + kProducer + " writes '" +
                       expected[c].unit + "'");
  }
  return layout;
}

// A row's cells against their columns' kinds, the digests and the stationary flag.
void check_row(const std::vector<ColumnInfo>& columns, const Record& r, const fs::path& file) {
  const auto at = [&](const std::string& why) {
    return TableError(file.string() + ":" + std::to_string(r.line) + ": " + why);
  };
  if (r.fields.size() != columns.size())
    throw at(std::to_string(r.fields.size()) + " fields, the header has " + std::to_string(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const std::string& v = r.fields[c];
    const ColumnInfo& col = columns[c];
    const auto bad = [&](const std::string& what) {
      return at("column " + std::to_string(c + 1) + " (" + col.name + "): '" + v + "' is not " + what);
    };
    double x = 0;
    std::int64_t i = 0;
    if (col.kind == CellKind::Number && !parse_number(v, x)) throw bad("a number (a missing value is an empty field)");
    if (col.kind == CellKind::Integer && !v.empty() && !parse_integer(v, i)) throw bad("an integer");
    if (col.name == "point" && v.empty()) throw bad("a point name");
    if ((col.name == "index" || col.name == "seed" || col.name == "cycles" || col.name == "steps") && (v.empty() || i < 0))
      throw bad("a non-negative integer");
    if (col.name == "stationary" && v != "0" && v != "1") throw bad("0 or 1");
    if ((col.name == "config_digest" || col.name == "checkpoint_digest") && !is_digest(v)) throw bad("32 hex digits");
  }
}

// ---------------------------------------------------------------------------------------
// Rows.

// A value as its cell: TOML strings without their quotes, floating-point numbers in the fewest
// digits that read back to the same double (toml++ writes 0.3 as 0.29999999999999999),
// integers and booleans as written.
std::string axis_cell(const std::string& toml_text) {
  if (toml_text.size() >= 2 && (toml_text.front() == '"' || toml_text.front() == '\'') && toml_text.back() == toml_text.front())
    return toml_text.substr(1, toml_text.size() - 2);
  double v = 0;
  if (toml_text.find_first_of(".eE") == std::string::npos || !parse_number(toml_text, v) || !std::isfinite(v))
    return toml_text;
  for (int digits = 1; digits < 17; ++digits) {
    const std::string s = number(v, digits);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return number(v, 17);
}

void add_scalar_cells(const Report& a, Row& row) {
  std::set<std::string> known;
  for (const ScalarColumn& s : scalar_columns()) known.insert(scalar_column(s));
  for (const auto& [section, scalars] : a.scalars)
    for (const auto& [name, s] : scalars)
      if (!known.count(section + "." + name))
        throw std::logic_error("the analysis has a scalar " + section + "." + name +
                               " that the results table has no column for: add it to kScalars in "
                               "analyzer/results_schema.cpp");
  for (const ScalarColumn& s : scalar_columns()) {
    const Scalar* v = a.find_scalar(s.section, s.name);
    row.push_back(v ? number(v->value, kScalarDigits) : "");
    if (s.has_error) row.push_back(v && v->error >= 0 ? number(v->error, kErrorDigits) : "");
  }
}

// Fig. 3 on the ensemble's common bins, exactly as aggregate() places a run's own bins (by
// their mean length, right-closed), so that the pooled values come out the same.
void add_length_cells(const Report& a, Row& row) {
  std::vector<double> sum(kLengthBins, 0.0), count(kLengthBins, 0.0);
  const auto* l = a.find_column("network/fn_by_length", "mean_l_over_2rav");
  const auto* f = a.find_column("network/fn_by_length", "fn_over_mean");
  const auto* c = a.find_column("network/fn_by_length", "count");
  if (l && f && c)
    for (std::size_t i = 0; i < l->size(); ++i) {
      if (!((*c)[i] > 0) || !std::isfinite((*l)[i])) continue;
      const long b = static_cast<long>(std::ceil((*l)[i] / kLengthBinWidth - 1e-9)) - 1;
      if (b < 0 || b >= kLengthBins)
        throw TableError("network/fn_by_length: a bin at l/2Rav = " + number((*l)[i], 6) +
                         " lies outside the table's bins (0, " + two_decimals(kLengthBins * kLengthBinWidth) + "]");
      sum[static_cast<std::size_t>(b)] += (*f)[i] * (*c)[i];
      count[static_cast<std::size_t>(b)] += (*c)[i];
    }
  for (int b = 0; b < kLengthBins; ++b) row.push_back(count[b] > 0 ? number(sum[b] / count[b], kCurveDigits) : "");
  for (int b = 0; b < kLengthBins; ++b) row.push_back(count[b] > 0 ? number(count[b], kCountDigits) : "");
}

void add_orientation_cells(const Report& a, Row& row) {
  for (const char* cls : {"long", "short"}) {
    const std::string table = std::string("orientation/") + cls;
    const auto* fn = a.find_column(table, "fn_over_mean");
    const auto* ft = a.find_column(table, "ft_over_mean");
    const auto* c = a.find_column(table, "count");
    const bool present = fn && ft && c;
    if (present && (fn->size() != kPhiBins || ft->size() != kPhiBins || c->size() != kPhiBins))
      throw std::logic_error(table + " has " + std::to_string(c->size()) + " bins, the results table " +
                             std::to_string(kPhiBins));
    for (const auto* col : {fn, ft, c})
      for (int q = 0; q < kPhiBins; ++q)
        row.push_back(present ? number((*col)[static_cast<std::size_t>(q)], col == c ? kCountDigits : kCurveDigits) : "");
  }
}

void add_cycle_cells(const TableLayout& layout, const Report& a, Row& row) {
  const std::size_t n = static_cast<std::size_t>(layout.cycles);
  std::vector<double> distance(n, kNaN), area(n, kNaN), peak(n, kNaN);
  const auto* cyc = a.find_column("hysteresis/cycles", "cycle");
  const auto* d = a.find_column("hysteresis/cycles", "loop_distance");
  const auto* ar = a.find_column("hysteresis/cycles", "loop_area");
  const auto* p = a.find_column("hysteresis/cycles", "sigma_yy_peak");
  if (cyc && d && ar && p)
    for (std::size_t i = 0; i < cyc->size(); ++i) {
      const double c = (*cyc)[i];
      if (!(c >= 1 && c <= static_cast<double>(layout.cycles)))
        throw TableError("hysteresis/cycles: cycle " + number(c, 6) + " is beyond the table's " +
                         std::to_string(layout.cycles) + " cycles (the design's largest loading.max_cycles)");
      const auto k = static_cast<std::size_t>(c) - 1;
      distance[k] = (*d)[i], area[k] = (*ar)[i], peak[k] = (*p)[i];
    }
  for (const auto* v : {&distance, &area, &peak})
    for (const double x : *v) row.push_back(number(x, kCurveDigits));
}

void add_branch_cells(const TableLayout& layout, const Report& a, Row& row) {
  const auto* cyc = a.find_column("modulus/curves", "cycle");
  const auto* br = a.find_column("modulus/curves", "branch");
  const auto* sig = a.find_column("modulus/curves", "sigma_yy");
  const auto* k = a.find_column("modulus/curves", "K");
  const Scalar* analysed = a.find_scalar("modulus", "cycle");
  std::vector<double> s, K;
  if (cyc && br && sig && k && analysed)
    for (std::size_t i = 0; i < cyc->size(); ++i)
      if ((*cyc)[i] == analysed->value && (*br)[i] == 1) s.push_back((*sig)[i]), K.push_back((*k)[i]);
  if (s.size() > static_cast<std::size_t>(layout.branch_samples))
    throw TableError("modulus/curves: the analysed loading branch has " + std::to_string(s.size()) +
                     " samples, the table " + std::to_string(layout.branch_samples) +
                     " (the design's largest loading.samples_per_branch + 1)");
  s.resize(static_cast<std::size_t>(layout.branch_samples), kNaN);
  K.resize(s.size(), kNaN);
  for (const double x : s) row.push_back(number(x, kBranchDigits));
  for (const double x : K) row.push_back(number(x, kBranchDigits));
}

// ---------------------------------------------------------------------------------------
// The manifest, DIR/sweep.json, read with the project's JSON library.

namespace rj = json::rj;

// Given, not the default: cereal's header makes the default accept NaN and Infinity, which are
// not JSON. The manifest's numbers are integers (seeds up to 2^64 - 1), read exactly as
// int64/uint64 whatever the flags; full precision keeps a double, should one be read, the one
// written.
constexpr unsigned kManifestParseFlags = rj::kParseFullPrecisionFlag;

// The member `key` of `v` (the first, if it is there twice); none when `v` is not an object.
const rj::Value* member(const rj::Value& v, const std::string& key) {
  if (!v.IsObject()) return nullptr;
  const rj::Value name(rj::StringRef(key.data(), static_cast<rj::SizeType>(key.size())));
  const auto m = v.FindMember(name);
  return m == v.MemberEnd() ? nullptr : &m->value;
}

// A field of the manifest as the type it must have; a field that is missing or of another type
// (a number that is not an integer where one is expected, a negative seed) names the file and
// the field.
class ManifestFields {
 public:
  explicit ManifestFields(const fs::path& file) : file_(file) {}
  const rj::Value& object(const rj::Value* v, const std::string& what) const {
    return checked(v, &rj::Value::IsObject, what);
  }
  rj::Value::ConstArray array(const rj::Value* v, const std::string& what) const {
    return checked(v, &rj::Value::IsArray, what).GetArray();
  }
  std::string string(const rj::Value* v, const std::string& what) const {
    const rj::Value& s = checked(v, &rj::Value::IsString, what);
    return std::string(s.GetString(), s.GetStringLength());
  }
  std::int64_t int64(const rj::Value* v, const std::string& what) const {
    return checked(v, &rj::Value::IsInt64, what).GetInt64();
  }
  std::uint64_t uint64(const rj::Value* v, const std::string& what) const {
    return checked(v, &rj::Value::IsUint64, what).GetUint64();
  }

 private:
  const rj::Value& checked(const rj::Value* v, bool (rj::Value::*is)() const, const std::string& what) const {
    if (!v || !(v->*is)()) throw TableError(file_.string() + ": " + what + " is missing or of the wrong type");
    return *v;
  }
  const fs::path& file_;
};

}  // namespace

// ---------------------------------------------------------------------------------------

std::string sidecar_text(const TableLayout& layout) {
  std::vector<SidecarRow> rows;
  for (const ColumnInfo& c : table_columns(layout)) rows.push_back({c.name, c.unit, c.description});
  return sidecar_text(rows);
}

fs::path lock_path(const fs::path& table) { return table.string() + ".lock"; }

std::string text_digest(const std::string& text) {
  const XXH128_hash_t h = XXH3_128bits(text.data(), text.size());
  char buf[40];
  std::snprintf(buf, sizeof buf, "%016" PRIx64 "%016" PRIx64, static_cast<std::uint64_t>(h.high64),
                static_cast<std::uint64_t>(h.low64));
  return buf;
}

void read_run_facts(const fs::path& run_dir, RunFacts& f) {
  const fs::path journal = run_dir / ckpt::kJournalFile;
  if (!fs::exists(journal)) throw TableError(journal.string() + ": no journal: not a finished run");
  const ckpt::JournalRead j = ckpt::read_journal(journal);
  const auto text = [](const ckpt::Event& e, const char* key) -> std::string {
    const auto* v = e.find(key);
    return v && std::holds_alternative<std::string>(*v) ? std::get<std::string>(*v) : std::string();
  };
  const auto integer = [](const ckpt::Event& e, const char* key) -> std::optional<std::int64_t> {
    const auto* v = e.find(key);
    if (v && std::holds_alternative<std::int64_t>(*v)) return std::get<std::int64_t>(*v);
    return std::nullopt;
  };
  const auto real = [](const ckpt::Event& e, const char* key) -> std::optional<double> {
    const auto* v = e.find(key);
    if (v && std::holds_alternative<double>(*v)) return std::get<double>(*v);
    if (v && std::holds_alternative<std::int64_t>(*v)) return static_cast<double>(std::get<std::int64_t>(*v));
    return std::nullopt;
  };
  const ckpt::Event* finished = nullptr;
  f.stationary_cycle.reset();
  // Each process that ran the run journals its loop's timing when it stops or finishes.
  double cpu = 0, wall = 0;
  for (const ckpt::Event& e : j.events) {
    if (e.type == "run_finished") finished = &e;
    if (e.type == "limit_cycle_reached") f.stationary_cycle = integer(e, "cycle");
    if (e.type == "run_stopped" || e.type == "run_finished") cpu += real(e, "cpu_seconds").value_or(0), wall += real(e, "seconds").value_or(0);
  }
  if (!finished) throw TableError(journal.string() + ": no run_finished event: the run is not finished");
  f.finish_reason = text(*finished, "reason");
  f.cycles = integer(*finished, "cycles").value_or(0);
  f.steps = integer(*finished, "step").value_or(0);
  f.checkpoint = fs::path(text(*finished, "checkpoint")).filename().string();
  f.cpu_seconds.reset();
  f.wall_seconds.reset();
  if (real(*finished, "cpu_seconds")) f.cpu_seconds = cpu, f.wall_seconds = wall;
  f.checkpoint_digest.clear();
  // The digest journaled with the checkpoint's own event (cycle_completed, or checkpoint_adopted
  // when a crash lost that event and the resume adopted the file).
  for (const ckpt::Event& e : j.events)
    if (fs::path(text(e, "checkpoint")).filename() == f.checkpoint && !text(e, "digest").empty())
      f.checkpoint_digest = text(e, "digest");
  if (f.checkpoint.empty() || f.checkpoint_digest.empty())
    throw TableError(journal.string() + ": the journal records no digest for the final checkpoint '" + f.checkpoint + "'");
}

Row make_row(const TableLayout& layout, const RunFacts& f, const Report& a) {
  if (f.axis_values.size() != layout.axes.size())
    throw std::logic_error("make_row: " + std::to_string(f.axis_values.size()) + " axis values for " +
                           std::to_string(layout.axes.size()) + " axes");
  Row row = {f.point, integer_cell(f.index), std::to_string(f.seed)};
  for (const std::string& v : f.axis_values) row.push_back(axis_cell(v));
  row.push_back(f.config_digest);
  row.push_back(f.checkpoint);
  row.push_back(f.checkpoint_digest);
  row.push_back(integer_cell(f.cycles));
  row.push_back(f.finish_reason);
  row.push_back(f.finish_reason == "limit_cycle" ? "1" : "0");
  row.push_back(f.stationary_cycle ? integer_cell(*f.stationary_cycle) : "");
  row.push_back(integer_cell(f.steps));
  row.push_back(f.cpu_seconds ? number(*f.cpu_seconds, 6) : "");
  row.push_back(f.wall_seconds ? number(*f.wall_seconds, 6) : "");
  row.push_back(f.producer);
  add_scalar_cells(a, row);
  add_length_cells(a, row);
  add_orientation_cells(a, row);
  add_cycle_cells(layout, a, row);
  add_branch_cells(layout, a, row);
  return row;
}

Row finished_run_row(const TableLayout& layout, const fs::path& run_dir, RunFacts f, const RunData& run,
                     const Report& a) {
  read_run_facts(run_dir, f);
  const fs::path journal = run_dir / ckpt::kJournalFile;
  if (run.cycles.empty() || run.cycles.back().file.filename() != f.checkpoint)
    throw TableError(journal.string() + ": run_finished names checkpoint " + f.checkpoint + ", the newest on disk is " +
                     (run.cycles.empty() ? std::string("none") : run.cycles.back().file.filename().string()));
  // The analysed checkpoint's verified digest is the second word of the analysis' cache key
  // ("checkpoints/cycle-0012.h5 DIGEST | ...", analysis_cache_key).
  std::string verified;
  if (const auto texts = a.texts.find("run"); texts != a.texts.end())
    if (const auto key = texts->second.find("cache_key"); key != texts->second.end())
      verified = key->second.substr(key->second.find(' ') + 1, 32);
  if (verified != f.checkpoint_digest)
    throw TableError((run_dir / ckpt::kCheckpointsDir / f.checkpoint).string() + ": the analysis read state digest '" + verified +
                     "', the journal recorded " + f.checkpoint_digest);
  return make_row(layout, f, a);
}

std::optional<std::size_t> ResultsTable::find(const std::string& point) const {
  const auto p = column_index.find("point");
  if (p == column_index.end()) return std::nullopt;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows[r][p->second] == point) return r;
  return std::nullopt;
}

const std::string& ResultsTable::cell(std::size_t r, const std::string& column) const {
  static const std::string kEmpty;
  const auto c = column_index.find(column);
  return c == column_index.end() ? kEmpty : rows[r][c->second];
}

namespace {

ResultsTable read_table_text(const fs::path& file, std::string* raw) {
  ResultsTable t;
  t.file = file;
  std::error_code ec;
  if (!fs::exists(file, ec)) return t;
  const std::string text = read_text(file);
  if (raw) *raw = text;
  const std::vector<Record> records = parse_csv(text, file.string());
  if (records.empty()) throw TableError(file.string() + ":1: empty: expected a header line (point,index,seed,...)");
  t.header = records.front().fields;
  const fs::path side = sidecar_path(file);
  if (!fs::exists(side, ec))
    throw TableError(side.string() + ": missing: the table " + file.string() +
                     " is read with its units sidecar (keep the two files together)");
  t.layout = checked_header(t.header, parse_csv(read_text(side), side.string()), file, side);
  for (std::size_t c = 0; c < t.header.size(); ++c) t.column_index[t.header[c]] = c;
  const std::vector<ColumnInfo> columns = table_columns(t.layout);
  std::map<std::string, std::size_t> seen;
  for (std::size_t k = 1; k < records.size(); ++k) {
    check_row(columns, records[k], file);
    const std::string& point = records[k].fields[0];
    if (const auto it = seen.find(point); it != seen.end())
      throw TableError(file.string() + ":" + std::to_string(records[k].line) + ": point " + point +
                       " is already on line " + std::to_string(it->second));
    seen[point] = records[k].line;
    t.rows.push_back(records[k].fields);
    t.lines.push_back(records[k].line);
  }
  return t;
}

}  // namespace

ResultsTable read_table(const fs::path& file) { return read_table_text(file, nullptr); }

void check_layout(const ResultsTable& t, const TableLayout& layout) {
  if (t.header.empty() || t.layout == layout) return;
  const std::vector<ColumnInfo> expected = table_columns(layout);
  std::size_t c = 0;
  while (c < expected.size() && c < t.header.size() && expected[c].name == t.header[c]) ++c;
  std::string what;
  if (c < expected.size() && c < t.header.size())
    what = "column " + std::to_string(c + 1) + " is '" + t.header[c] + "' where this sweep's table has '" + expected[c].name + "'";
  else if (c < expected.size() || c < t.header.size())
    what = "it has " + std::to_string(t.header.size()) + " columns, this sweep's table " + std::to_string(expected.size());
  else
    what = "its design axes differ in key or unit (see " + sidecar_path(t.file).string() + ")";
  throw TableError(t.file.string() + ":1: the table's header is not this sweep's: " + what +
                   " (another design, e.g. other axes or max_cycles); write this sweep's rows into another file "
                   "(--results FILE)");
}

Appended append_row(const fs::path& file, const TableLayout& layout, const Row& row,
                    const std::vector<std::string>& same_configuration) {
  const std::vector<ColumnInfo> columns = table_columns(layout);
  if (row.size() != columns.size())
    throw std::logic_error("append_row: a row of " + std::to_string(row.size()) + " cells for " +
                           std::to_string(columns.size()) + " columns");
  std::error_code ec;
  fs::create_directories(ckpt::directory_of(file), ec);
  const TableLock lock(lock_path(file));
  std::string raw;
  const ResultsTable t = read_table_text(file, &raw);
  check_layout(t, layout);
  std::size_t digest_col = 0;
  while (columns[digest_col].name != "config_digest") ++digest_col;
  if (const auto r = t.find(row[0])) {
    const std::string& recorded = t.rows[*r][digest_col];
    if (recorded == row[digest_col] ||
        std::find(same_configuration.begin(), same_configuration.end(), recorded) != same_configuration.end())
      return Appended::AlreadyPresent;
    throw TableError(file.string() + ":" + std::to_string(t.lines[*r]) + ": point " + row[0] + " is recorded with config_digest " +
                     t.rows[*r][digest_col] + ", this run's configuration has " + row[digest_col] +
                     ": the table holds a run of another configuration under this name; write into another file "
                     "(--results FILE)");
  }
  if (t.header.empty()) {
    // A new table: its sidecar first, so that no table is ever without it.
    write_durably(sidecar_path(file), sidecar_text(layout), false);
    std::vector<std::string> names;
    for (const ColumnInfo& c : columns) names.push_back(c.name);
    raw = csv_line(names);
  }
  if (!raw.empty() && raw.back() != '\n') raw += '\n';
  write_durably(file, raw + csv_line(row), true);
  return Appended::Added;
}

namespace {

// One row's cells as numbers, by column name; a failure names the file and the row's line.
class RowCells {
 public:
  RowCells(const ResultsTable& t, std::size_t r) : t_(t), r_(r) {}
  double operator()(const std::string& column) const {
    const auto c = t_.column_index.find(column);
    if (c == t_.column_index.end()) throw fail("no column " + column);
    double v = kNaN;
    if (!parse_number(t_.rows[r_][c->second], v)) throw fail("column " + column + ": not a number");
    return v;
  }
  const TableLayout& layout() const { return t_.layout; }

 private:
  TableError fail(const std::string& why) const {
    return TableError(t_.file.string() + ":" + std::to_string(t_.lines.at(r_)) + ": " + why);
  }
  const ResultsTable& t_;
  std::size_t r_;
};

void scalars_from_row(const RowCells& value, Report& rep) {
  for (const ScalarColumn& s : scalar_columns()) {
    const double err = s.has_error ? value(scalar_column(s) + "_error") : -1;
    rep.scalar(s.section, s.name, value(scalar_column(s)), s.unit, s.meaning, std::isfinite(err) ? err : -1);
  }
}

// The common bins with contacts, each at its centre: aggregate() places it in the same bin.
Table length_table_from_row(const RowCells& value) {
  std::vector<double> centre, fn, count;
  for (int b = 0; b < kLengthBins; ++b) {
    const double c = value(length_column("count", b));
    if (!(c > 0)) continue;
    centre.push_back((b + 0.5) * kLengthBinWidth);
    fn.push_back(value(length_column("fn_over_mean", b)));
    count.push_back(c);
  }
  Table f;
  f.add("l_over_2rav", "1", centre);
  f.add("mean_l_over_2rav", "1", centre);
  f.add("fn_over_mean", "1", fn);
  f.add("count", "1", count);
  return f;
}

// Every bin, as the run's own histogram has them (an empty one: count 0, NaN means); none at
// all when the run had no such table (its counts are missing).
std::optional<Table> orientation_table_from_row(const RowCells& value, const char* cls) {
  std::vector<double> phi, fn, ft, count;
  bool present = false;
  for (int q = 0; q < kPhiBins; ++q) {
    phi.push_back(phi_centre(q));
    fn.push_back(value(phi_column(cls, "fn_over_mean", q)));
    ft.push_back(value(phi_column(cls, "ft_over_mean", q)));
    count.push_back(value(phi_column(cls, "count", q)));
    present = present || !std::isnan(count.back());
  }
  if (!present) return std::nullopt;
  Table o;
  o.add("phi_deg", "deg", phi);
  o.add("fn_over_mean", "1", fn);
  o.add("ft_over_mean", "1", ft);
  o.add("count", "1", count);
  return o;
}

// The cycles the run had: those with any of their three cells present.
Table cycles_table_from_row(const RowCells& value) {
  const std::int64_t n = value.layout().cycles;
  std::vector<double> cycle, distance, area, peak;
  for (std::int64_t k = 1; k <= n; ++k) {
    const double d = value(cycle_column("loop_distance", k, n));
    const double a = value(cycle_column("loop_area", k, n));
    const double p = value(cycle_column("sigma_yy_peak", k, n));
    if (std::isnan(d) && std::isnan(a) && std::isnan(p)) continue;
    cycle.push_back(static_cast<double>(k));
    distance.push_back(d), area.push_back(a), peak.push_back(p);
  }
  Table h;
  h.add("cycle", "1", cycle);
  h.add("loop_area", "J/m^3", area);
  h.add("sigma_yy_peak", "Pa", peak);
  h.add("loop_distance", "1", distance);
  return h;
}

// modulus/curves as far as k_at_stress reads it: the analysed cycle's loading branch (1).
Table branch_table_from_row(const RowCells& value) {
  const std::int64_t n = value.layout().branch_samples;
  const double analysed = value("modulus.cycle");
  std::vector<double> cycle, branch, sigma, K;
  for (std::int64_t k = 0; k < n; ++k) {
    const double s = value(sample_column("sigma_yy", k, n));
    const double kk = value(sample_column("K", k, n));
    if (std::isnan(s) && std::isnan(kk)) continue;
    cycle.push_back(analysed), branch.push_back(1), sigma.push_back(s), K.push_back(kk);
  }
  Table m;
  m.add("cycle", "1", cycle);
  m.add("branch", "1", branch);
  m.add("sigma_yy", "Pa", sigma);
  m.add("K", "Pa", K);
  return m;
}

}  // namespace

RunAnalysis report_from_row(const ResultsTable& t, std::size_t r) {
  const RowCells value(t, r);
  RunAnalysis ra;
  ra.name = t.cell(r, "point");
  ra.stationary = t.cell(r, "stationary") == "1";
  Report& rep = ra.report;
  scalars_from_row(value, rep);
  rep.text("run", "point", ra.name);
  rep.text("run", "config_digest", t.cell(r, "config_digest"));
  rep.text("run", "analysed_checkpoint", ckpt::checkpoint_relative(t.cell(r, "checkpoint")));
  rep.text("run", "checkpoint_digest", t.cell(r, "checkpoint_digest"));
  rep.text("run", "producer", t.cell(r, "producer"));
  rep.tables["network/fn_by_length"] = length_table_from_row(value);
  for (const char* cls : {"long", "short"})
    if (auto o = orientation_table_from_row(value, cls)) rep.tables[std::string("orientation/") + cls] = std::move(*o);
  rep.tables["hysteresis/cycles"] = cycles_table_from_row(value);
  rep.tables["modulus/curves"] = branch_table_from_row(value);
  return ra;
}

std::vector<RunAnalysis> analyses_from_table(const ResultsTable& t) {
  std::vector<RunAnalysis> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) out.push_back(report_from_row(t, r));
  return out;
}

SweepManifest read_manifest(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw TableError(file.string() + ": no sweep manifest (granular-sweep writes DIR/sweep.json before its first run)");
  const std::string text = read_text(file);
  rj::Document doc;
  doc.Parse<kManifestParseFlags>(text.data(), text.size());
  if (doc.HasParseError()) {  // named by the line of the offset rapidjson stopped at
    const auto at = text.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(doc.GetErrorOffset(), text.size()));
    throw TableError(file.string() + ":" + std::to_string(1 + std::count(text.begin(), at, '\n')) +
                     ": JSON: " + rj::GetParseError_En(doc.GetParseError()));
  }
  const ManifestFields need(file);
  SweepManifest m;
  std::vector<std::string> axis_keys;
  if (const rj::Value* layout = member(doc, "results_layout")) {
    TableLayout l;
    for (const rj::Value& a : need.array(member(*layout, "axes"), "results_layout.axes"))
      l.axes.push_back({need.string(member(a, "label"), "results_layout.axes[].label"),
                        need.string(member(a, "key"), "results_layout.axes[].key"),
                        need.string(member(a, "unit"), "results_layout.axes[].unit")});
    l.cycles = need.int64(member(*layout, "cycles"), "results_layout.cycles");
    l.branch_samples = need.int64(member(*layout, "branch_samples"), "results_layout.branch_samples");
    for (const AxisColumn& a : l.axes) axis_keys.push_back(a.key);
    m.layout = l;
  } else {
    for (const rj::Value& a : need.array(member(doc, "axes"), "axes"))
      axis_keys.push_back(need.string(member(a, "key"), "axes[].key"));
  }
  for (const rj::Value& p : need.array(member(doc, "points"), "points")) {
    ManifestPoint mp;
    mp.index = need.int64(member(p, "index"), "points[].index");
    mp.seed = need.uint64(member(p, "seed"), "points[].seed");
    mp.run_id = need.string(member(p, "run_id"), "points[].run_id");
    if (const rj::Value* digest = member(p, "config_digest"))
      mp.config_digest = need.string(digest, "points[].config_digest");
    const rj::Value& values = need.object(member(p, "values"), "points[].values");
    for (const std::string& key : axis_keys)
      mp.values.push_back(need.string(member(values, key), "points[].values." + key));
    m.points[need.string(member(p, "name"), "points[].name")] = std::move(mp);
  }
  return m;
}

}  // namespace gs::analysis
