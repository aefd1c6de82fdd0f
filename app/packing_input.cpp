// Packings from files: the checks shared by the CSV, LAMMPS and checkpoint readers.
#include "app/packing_input.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string_view>

#include "sim/grain_grid.hpp"

namespace gs {

namespace {

// A value in a message: six significant digits, as a reader compares them with its file.
std::string g6(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// A radius may exceed the configuration's range by this fraction of the bound: a CSV written
// with printf's default six significant digits rounds a radius by up to 5e-6 of itself, so
// the file of a packing made with this configuration passes, while a wrong
// packing.mean_radius or packing.polydispersity is off by percents and does not.
constexpr double kRadiusTolerance = 1e-5;

// How the messages name the grains of a packing: by their file, line or row and number.
class Names {
 public:
  explicit Names(const PackingOrigin& o) : o_(o) {}

  // "FILE:LINE: " or "FILE:/state/grains/x row 7: ".
  std::string at(std::size_t k, const char* dataset) const {
    if (!o_.rows) return o_.file + ":" + std::to_string(o_.place[k]) + ": ";
    return o_.file + ":/state/grains/" + dataset + " row " + std::to_string(o_.place[k]) + ": ";
  }
  // "grain 3" or "atom 12".
  std::string grain(std::size_t k) const { return o_.label + " " + std::to_string(o_.number[k]); }
  // Where a pair is named: the line of the later grain, or /state/grains.
  std::string at_pair(std::size_t a, std::size_t b) const {
    if (!o_.rows) return o_.file + ":" + std::to_string(std::max(o_.place[a], o_.place[b])) + ": ";
    return o_.file + ":/state/grains: ";
  }
  // "grains 3 (line 5) and 7 (line 9)".
  std::string pair(std::size_t a, std::size_t b) const {
    if (o_.place[b] < o_.place[a]) std::swap(a, b);
    const char* place = o_.rows ? "row" : "line";
    return o_.label + "s " + std::to_string(o_.number[a]) + " (" + place + " " + std::to_string(o_.place[a]) +
           ") and " + std::to_string(o_.number[b]) + " (" + place + " " + std::to_string(o_.place[b]) + ")";
  }
  const std::string& file() const { return o_.file; }
  const std::string& box() const { return o_.box; }

 private:
  const PackingOrigin& o_;
};

// Finite coordinates, positive radii.
void check_values(const Grains& g, const Names& names) {
  for (std::size_t k = 0; k < g.size(); ++k) {
    for (auto [name, v] : {std::pair{"x", g.x[k]}, {"y", g.y[k]}, {"radius", g.radius[k]}})
      if (!std::isfinite(v))
        throw PackingError(names.at(k, name) + names.grain(k) + ": " + name + " = " + g6(v) + " is not a finite number");
    if (!(g.radius[k] > 0.0))
      throw PackingError(names.at(k, "radius") + names.grain(k) + ": radius = " + g6(g.radius[k]) + " m is not positive");
  }
}

void check_radii(const Grains& g, const Config& c, const Names& names) {
  const double Rav = c.packing.mean_radius, delta = c.packing.polydispersity;
  const double lo = Rav * (1.0 - delta), hi = Rav * (1.0 + delta);
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double r = g.radius[k];
    if (r >= lo * (1.0 - kRadiusTolerance) && r <= hi * (1.0 + kRadiusTolerance)) continue;
    const auto [min, max] = std::minmax_element(g.radius.begin(), g.radius.end());
    throw PackingError(names.at(k, "radius") + names.grain(k) + ": radius " + g6(r) +
                       " m is outside the configuration's radii Rav [1 - delta, 1 + delta] = [" + g6(lo) + ", " +
                       g6(hi) + "] m (packing.mean_radius = " + g6(Rav) + " m, packing.polydispersity = " +
                       g6(delta) + "); the file's radii span [" + g6(*min) + ", " + g6(*max) +
                       "] m: set packing.mean_radius = " + g6(0.5 * (*min + *max)) + " and packing.polydispersity = " +
                       g6((*max - *min) / (*max + *min)) + " to match it");
  }
}

// x into [0, W); a centre a rounding below 0 wraps to W itself, which is 0.
void wrap_x(Grains& g, double width) {
  for (std::size_t k = 0; k < g.size(); ++k) {
    double x = g.x[k];
    if (x >= 0.0 && x < width) continue;
    x -= width * std::floor(x / width);
    g.x[k] = x < width ? x : 0.0;
  }
}

void check_walls(const Grains& g, const Walls& w, double limit, const Names& names) {
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double y = g.y[k], r = g.radius[k];
    if (!(y > w.y_bottom && y < w.y_top))
      throw PackingError(names.at(k, "y") + names.grain(k) + ": its centre y = " + g6(y) +
                         " m is not between the walls y = " + g6(w.y_bottom) + " and " + g6(w.y_top) + " m (" +
                         names.box() + ")");
    // The wall overlaps as the engine measures them (sim/measure.cpp, max_relative_overlap).
    const double bottom = (w.y_bottom - (y - r)) / r, top = (y + r - w.y_top) / r;
    if (bottom <= limit && top <= limit) continue;
    const bool low = bottom > limit;
    throw PackingError(names.at(k, "y") + names.grain(k) + " crosses the " + (low ? "bottom" : "top") +
                       " wall y = " + g6(low ? w.y_bottom : w.y_top) + " m by " + g6(low ? bottom : top) +
                       " of its radius (y = " + g6(y) + " m, r = " + g6(r) +
                       " m; packing.max_initial_overlap = " + g6(limit) + "; " + names.box() + ")");
  }
}

// The minimum image convention finds every listed pair only if no pair cutoff (two largest
// radii plus the skin) exceeds half the period (config.cpp checks packing.width alike).
void check_width(const Grains& g, const Walls& w, const Config& c, const Names& names) {
  const double r_max = *std::max_element(g.radius.begin(), g.radius.end());
  const double cutoff = 2.0 * r_max + c.neighbors.skin * c.packing.mean_radius;
  if (w.width >= 2.0 * cutoff) return;
  throw PackingError(names.file() + ": the box width W = " + g6(w.width) + " m (" + names.box() +
                     ") is too narrow for the periodic minimum image: it must be >= 2 (2 r_max + "
                     "neighbors.skin x packing.mean_radius) = " + g6(2.0 * cutoff) + " m with r_max = " +
                     g6(r_max) + " m");
}

// Coincident centres first (whatever the limit), then overlaps above the limit; each pair is
// seen once, from its later row, and the pair named is the first in row order.
void check_pairs(const Grains& g, const Walls& w, const std::vector<double>& x_read, double limit,
                 const Names& names) {
  const std::size_t n = g.size();
  const double r_max = *std::max_element(g.radius.begin(), g.radius.end());
  GrainGrid grid(w.width, w.y_bottom, w.gap(), 2.0 * r_max);  // any overlapping pair is within 2 r_max
  struct Found {
    std::size_t a = 0, b = 0;
    double overlap = -1.0;
  };
  Found coincident, first, worst;
  std::size_t above = 0;
  for (std::size_t b = 0; b < n; ++b) {
    grid.for_each_near(g, g.x[b], g.y[b], [&](std::int32_t j, double dx, double dy) {
      const auto a = static_cast<std::size_t>(j);
      const double d2 = dx * dx + dy * dy;
      if (d2 == 0.0) {
        if (coincident.overlap < 0.0 || a < coincident.a) coincident = {a, b, 0.0};
        return true;
      }
      const double overlap = (g.radius[a] + g.radius[b] - std::sqrt(d2)) / std::min(g.radius[a], g.radius[b]);
      if (overlap <= limit) return true;
      ++above;
      if (first.overlap < 0.0 || (first.b == b && a < first.a)) first = {a, b, overlap};
      if (overlap > worst.overlap) worst = {a, b, overlap};
      return true;
    });
    if (coincident.overlap >= 0.0) break;
    grid.insert(static_cast<std::int32_t>(b), g.x[b], g.y[b]);
  }
  if (coincident.overlap >= 0.0) {
    const auto [a, b, ov] = coincident;
    throw PackingError(names.at_pair(a, b) + names.pair(a, b) + " coincide: both centres at (" + g6(g.x[b]) + ", " +
                       g6(g.y[b]) + ") m, where no contact normal exists");
  }
  if (above == 0) return;
  // A grain found outside [0, W] and wrapped: perhaps the box is not the file's.
  const auto wrapped = [&](std::size_t k) {
    if (x_read[k] >= 0.0 && x_read[k] <= w.width) return std::string();
    return "; " + names.grain(k) + "'s x = " + g6(x_read[k]) + " m was outside [0, W) = [0, " + g6(w.width) +
           ") m and wrapped into it (" + names.box() + ")";
  };
  std::string text = names.at_pair(first.a, first.b) + names.pair(first.a, first.b) + " overlap by " +
                     g6(first.overlap) + " of the smaller radius (packing.max_initial_overlap = " + g6(limit) + ")" +
                     wrapped(first.a) + wrapped(first.b);
  if (above > 1)
    text += "; " + std::to_string(above) + " pairs exceed it, the most " + names.pair(worst.a, worst.b) +
            " by " + g6(worst.overlap);
  throw PackingError(text);
}

}  // namespace

void check_packing(Packing& p, const Config& c) {
  Grains& g = p.grains;
  const Walls& w = p.walls;
  PackingOrigin& o = p.origin;
  if (o.number.size() != g.size() || o.place.size() != g.size()) {
    // A packing made in code (tests) has no origin: rows and numbers from 0.
    o.rows = true;
    o.number.resize(g.size());
    o.place.resize(g.size());
    for (std::size_t k = 0; k < g.size(); ++k) o.number[k] = o.place[k] = static_cast<std::int64_t>(k);
  }
  if (o.box.empty()) o.box = "the packing's box";
  const Names names(o);
  if (g.size() == 0) throw PackingError(names.file() + ": no grains");
  if (!(std::isfinite(w.width) && w.width > 0.0 && std::isfinite(w.y_bottom) && std::isfinite(w.y_top) &&
        w.y_bottom < w.y_top))
    throw PackingError(names.file() + ": the box (" + names.box() + ") is not a box: W = " + g6(w.width) +
                       " m, walls at y = " + g6(w.y_bottom) + " and " + g6(w.y_top) +
                       " m (expected W > 0 and the bottom wall below the top one)");
  const double limit = c.packing.max_initial_overlap;
  check_values(g, names);
  check_radii(g, c, names);
  const std::vector<double> x_read(g.x.begin(), g.x.end());
  wrap_x(g, w.width);
  check_walls(g, w, limit, names);
  check_width(g, w, c, names);
  check_pairs(g, w, x_read, limit, names);
}

double parse_field(const std::string& text, int column, const char* name, const std::string& where) {
  const std::string what = where + "column " + std::to_string(column) + " (" + name + ")";
  if (text.empty()) throw PackingError(what + " is empty");
  // strtod skips leading blanks and reads hexadecimal; neither is a number of these files.
  const bool starts = std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '-' || text[0] == '+' ||
                      text[0] == '.' || std::isalpha(static_cast<unsigned char>(text[0]));
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  const bool hex = text.find_first_of("xX") != std::string::npos;
  if (!starts || hex || end == text.c_str() || *end != '\0')
    throw PackingError(what + ": '" + text + "' is not a number");
  if (!std::isfinite(x)) throw PackingError(what + ": '" + text + "' is not a finite number");
  return x;
}

namespace {

// The fields of a CSV line (its comment cut off): split at commas when it has one, else at
// blanks; each trimmed. "0.1,,0.2" has an empty second field, "0.1,0.2," an empty third.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  if (line.find(',') == std::string::npos) {
    std::istringstream is(line);
    for (std::string w; is >> w;) out.push_back(w);
    return out;
  }
  std::istringstream is(line);
  for (std::string f; std::getline(is, f, ',');) {
    const auto a = f.find_first_not_of(" \t"), b = f.find_last_not_of(" \t");
    out.push_back(a == std::string::npos ? std::string() : f.substr(a, b - a + 1));
  }
  if (line.back() == ',') out.emplace_back();  // getline drops the empty last field
  return out;
}

// A header names the columns: no field of it starts like a number or reads as one ("nan").
bool is_header(const std::vector<std::string>& fields) {
  return std::all_of(fields.begin(), fields.end(), [](const std::string& f) {
    if (f.empty() || std::string_view("0123456789+-.").find(f[0]) != std::string_view::npos) return false;
    char* end = nullptr;
    std::strtod(f.c_str(), &end);
    return !(end != f.c_str() && *end == '\0');
  });
}

}  // namespace

Packing read_csv_packing(const std::string& path, const Config& c) {
  std::ifstream in(path);
  if (!in) throw PackingError(path + ": cannot open packing file");
  const double Rav = c.packing.mean_radius;
  Packing p;
  p.walls.width = c.packing.width * Rav;
  p.walls.y_bottom = 0.0;
  p.walls.y_top = c.packing.height * Rav;
  PackingOrigin& o = p.origin;
  o.file = path;
  o.box = "the configured box: packing.width x packing.height Rav";
  std::string line;
  std::vector<double> xs, ys, rs;
  bool first = true;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    const std::vector<std::string> f = csv_fields(line);
    const bool header = first && is_header(f);
    first = false;
    if (f.size() != 3)
      throw PackingError(where + std::to_string(f.size()) + (header ? " column names" : " columns") +
                         ", expected 3: x, y, r [m]");
    if (header) continue;
    xs.push_back(parse_field(f[0], 1, "x", where));
    ys.push_back(parse_field(f[1], 2, "y", where));
    rs.push_back(parse_field(f[2], 3, "r", where));
    o.place.push_back(lineno);
  }
  if (in.bad()) throw PackingError(path + ": cannot read packing file");
  if (xs.empty()) throw PackingError(path + ": no grains (expected lines of x, y, r [m])");
  Grains& g = p.grains;
  g.resize(xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) {
    g.id[k] = static_cast<std::int64_t>(k);
    g.x[k] = xs[k];
    g.y[k] = ys[k];
    g.radius[k] = rs[k];
    o.number.push_back(static_cast<std::int64_t>(k));
  }
  check_packing(p, c);
  return p;
}

}  // namespace gs
