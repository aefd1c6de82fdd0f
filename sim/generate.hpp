#pragma once
// Initial packings: random non-overlapping placement (Sec. II) or a user-supplied packing.
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/config.hpp"
#include "sim/state.hpp"

namespace gs {

// The run's one random generator. std::mt19937_64's raw output is specified by the standard,
// unlike std::uniform_real_distribution, so uniform() is converted here: same bits everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::string state() const;
  void set_state(const std::string& text);  // throws std::invalid_argument

 private:
  std::mt19937_64 engine_;
};

// A packing that cannot be made from the given input (exit code 2).
class PackingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the grains of a packing read from a file stand in it, for the messages of the packing
// check (app/packing_input.hpp): "FILE:LINE: grain 3 ..." or "FILE:/state/grains row 3: ...".
struct PackingOrigin {
  std::string file;                   // packing.file; empty for a random packing
  bool rows = false;                  // false: `place` holds lines of a text file; true: rows of /state/grains
  std::string label = "grain";        // what the file calls a grain: "grain", or "atom" (LAMMPS)
  std::vector<std::int64_t> number;   // per grain: its number in the file (CSV row from 0, atom ID, id)
  std::vector<std::int64_t> place;    // per grain: its line (from 1) or its row of /state/grains
  std::string box;                    // where the box comes from, e.g. "the file's xlo xhi ylo yhi"
};

struct Packing {
  Grains grains;  // id, x, y, radius set; dynamics zero
  Walls walls;
  PackingOrigin origin;
};

// N radii uniform in [Rav(1-delta), Rav(1+delta)], placed one by one (largest first) at
// uniformly random positions that overlap neither placed grains nor walls. Box: W = width Rav
// periodic in x, walls at y = 0 and y = height Rav.
Packing random_packing(const Config& c, Rng& rng);

// Rows in Z (Morton) order of square cells of side `cell` [m] (ties by id; ids unchanged):
// the step loop's tiles of consecutive rows then cover compact patches, so most pairs have
// both grains in one tile and its grains in the caches (docs/PERFORMANCE.md). A new run's
// packing is sorted once, before its first step; the order is part of its state after that.
void sort_spatially(Grains& g, const Walls& w, double cell);

}  // namespace gs
