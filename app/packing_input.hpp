#pragma once
// Packings from files (packing.file): the one check that every packing passes whatever its
// format, the whole-number parsing of the text formats, and the CSV reader. Each reader (CSV:
// below, LAMMPS data file: app/lammps.hpp, checkpoint: app/snapshot.hpp) only parses,
// strictly, and records where each grain stands in its file; check_packing then applies the
// same rules to all three. read_packing_file (app/packing_file.hpp) picks the reader.
#include <string>

#include "sim/config.hpp"
#include "sim/generate.hpp"

namespace gs {

// The checks of a packing read from a file, in this order:
// - the box: finite, W > 0, y_bottom < y_top; at least one grain;
// - every x, y and radius finite, every radius > 0;
// - every radius within the configuration's Rav [1 - delta, 1 + delta] (packing.mean_radius,
//   packing.polydispersity; the time step, the skin and every length in Rav rest on them),
//   else the message gives the values of those keys that would match the file;
// - x wrapped into [0, W): x is periodic, so x = W is x = 0 (LAMMPS's read_data does the same);
// - every centre strictly between the walls, and no grain through a wall by more than
//   packing.max_initial_overlap x its radius;
// - W >= 2 (2 r_max + neighbors.skin) for the periodic minimum image;
// - no two grains at one centre (their contact normal is undefined), and no pair overlapping
//   by more than packing.max_initial_overlap x the smaller radius (a cell grid: O(N)).
// Throws PackingError (exit code 2) naming the file and the line (text files) or the row of
// /state/grains (checkpoints) of the grain, or of both grains of a pair.
void check_packing(Packing& p, const Config& c);

// A number of a text packing file, parsed whole: "0.02abc", "" and "0x" are not numbers, and
// "nan", "inf" or 1e999 are not finite. The message starts with `where` ("FILE:LINE: ") and
// names the column (from 1) and what it holds: "column 2 (y): '0.02abc' is not a number".
double parse_field(const std::string& text, int column, const char* name, const std::string& where);

// A CSV of x, y, r [m] in the configured box (W = packing.width Rav periodic in x, walls at
// y = 0 and packing.height Rav): exactly three columns, separated by commas or else by blanks,
// each a whole number; an optional header line of three names as the first line; '#' starts a
// comment. The packing is then checked as every packing from a file (check_packing
// above). Errors (PackingError, exit code 2) name the file and the line.
Packing read_csv_packing(const std::string& path, const Config& c);

}  // namespace gs
