#include "app/packing_file.hpp"

#include <filesystem>
#include <string>
#include <system_error>

#include "app/lammps.hpp"
#include "app/packing_input.hpp"
#include "app/snapshot.hpp"
#include "checkpoints/checkpoint.hpp"

namespace gs {

Packing read_packing_file(const Config& c) {
  namespace fs = std::filesystem;
  const std::string& file = c.packing.file;
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw PackingError(file + ": no such file (packing.file = \"" + file +
                       "\"; a relative path is taken from the working directory)");
  if (fs::path(file).extension() == ".h5") return packing_from_checkpoint(ckpt::read(file), file, c);
  if (is_lammps_data_file(file)) return read_lammps_packing(file, c);
  return read_csv_packing(file, c);
}

}  // namespace gs
