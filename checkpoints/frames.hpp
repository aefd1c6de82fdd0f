#pragma once
// Frames inside a cycle (docs/CHECKPOINT.md, "Frames inside a cycle"): with
// output.frames_per_branch = N, the states at 2N samples of cycle K, written into
//
//   RUN/frames/cycle-K.h5      every frame: grains, contacts and their drawn segments, walls
//   RUN/frames/cycle-K.xmf     XDMF temporal collection over the .h5 (ParaView plays the cycle)
//   RUN/frames/cycle-K.pvd     VTK time series over the .vtu files below
//   RUN/frames/cycle-K/frame-F-{grains,contacts,walls}.vtu
//
// Output only: nothing reads them back to continue a run. A cycle's files are complete or
// absent: the .h5 is written as cycle-K.h5.tmp and renamed once its last frame is in, then the
// .xmf and the .pvd, the names that open the cycle, are written; an interrupted cycle leaves a
// .tmp and .vtu files that no .xmf or .pvd names, and its rerun from the checkpoint before
// rewrites them. The bytes depend only on the frames, so a resumed run writes the same files.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "checkpoints/segments.hpp"

namespace gs::ckpt {

inline constexpr const char* kFramesFormatName = "granular-solids-frames";
inline constexpr std::int64_t kFramesFormatVersion = 1;

// One state at a frame sample, copied from the engine by the application (app/frames.cpp).
// Rows as in the engine's system; units as docs/CHECKPOINT.md's frames table gives them.
struct Frame {
  std::int64_t index = 0;  // 0 .. 2N - 1 in the cycle: loading's N, then unloading's N
  std::int64_t step = 0;
  std::string phase;       // "loading" or "unloading"
  double time = 0, eps_yy = 0, sigma_xx = 0, sigma_yy = 0, sigma_xy = 0;
  struct Walls {
    double width = 0, y_bottom = 0, y_top = 0, v_bottom = 0, v_top = 0;
    double force_bottom = 0, force_top = 0;  // normal force of the grains on each wall, compression positive
  } walls;
  struct Grains {
    std::vector<std::int64_t> id;
    std::vector<double> x, y, radius, vx, vy, omega, fx, fy;
  } grains;
  struct Contacts {  // grain-grain contacts in force (overlap > 0), i < j
    std::vector<std::int64_t> i, j;
    std::vector<double> normal_force, tangential_force, overlap;
  } contacts;
};

// The segments that draw the frame's contacts (checkpoints/segments.hpp).
inline Segments contact_segments(const Frame& f) {
  return contact_segments(f.grains.x, f.grains.y, f.contacts.i, f.contacts.j, f.walls.width);
}

struct FramesInfo {
  std::string producer, run_id;
  std::int64_t cycle = 0;
  std::int64_t frames_per_branch = 0;
};

// A frames file could not be written; the message names the file and the reason.
class FramesError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Debian's HDF5 is built without its thread-safety option, so the threads of one process that
// call it take turns: the frames' worker takes this lock around its HDF5 calls, and so does
// whoever calls HDF5 in another thread meanwhile (the runner's checkpoint writer).
std::mutex& hdf5_mutex();

// The frames of one cycle, written by a thread of their own as they come, so that the run
// goes on meanwhile: add() queues a copy (and waits only while a few frames are queued
// already); the worker writes them in order, then finish()'s index and names.
class FramesWriter {
 public:
  // Starts cycle info.cycle of RUN: removes what an earlier attempt at that cycle left (its
  // .h5, .xmf, .pvd and .vtu files, which this one rewrites). The worker's HDF5 calls take
  // `hdf5` when given (hdf5_mutex()).
  FramesWriter(const std::filesystem::path& run_dir, FramesInfo info, std::mutex* hdf5 = nullptr);
  // Waits for a finish() queued to be done; an unfinished cycle is dropped where it stands
  // and its .tmp removed.
  ~FramesWriter();
  FramesWriter(const FramesWriter&) = delete;
  FramesWriter& operator=(const FramesWriter&) = delete;

  std::int64_t cycle() const;
  // Queues frame f for the .h5 and its .vtu files; frames come in index order. Throws the
  // FramesError of an earlier frame that failed.
  void add(Frame f);
  // Queues the end: the index, the .h5 closed, synced and renamed, then the .xmf and the .pvd
  // (atomic and durable: checkpoints/persist.hpp).
  void finish();
  // Until everything queued is written (any thread); throws the worker's FramesError.
  void wait();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The frames file's fields as a Markdown table (docs/CHECKPOINT.md shows it).
std::string frames_schema_markdown();

}  // namespace gs::ckpt
