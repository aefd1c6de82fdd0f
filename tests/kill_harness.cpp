// Kill anywhere: runs a small protocol, kills it with SIGKILL at chosen fault points (inside a
// checkpoint write, between a checkpoint and its journal event, in the middle of a journal
// line) and at random instants, resumes each time, and finally compares every checkpoint's
// digest with an uninterrupted run's. ctest runs a short version; scripts/soak a long one.
//
//   kill_harness --sim build/app/granular-sim [--kills N] [--seed S] [--workdir DIR]
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/journal.hpp"

namespace fs = std::filesystem;

namespace {

const char* kConfig = R"(# small and fast: the machinery, not the physics
[packing]
grains = 100
width = 20.0
height = 40.0
[compaction]
wall_speed = 10.0
relax_max_time = 0.003
[loading]
inertial_number = 1e-2
samples_per_branch = 20
max_cycles = 4
min_cycles = 4
)";

struct Outcome {
  bool killed = false;  // ended by SIGKILL (ours or a fault point's)
  int code = -1;        // exit code otherwise
};

// Starts the simulator (run or resume), optionally with a fault point, and kills it after
// `kill_after` unless it ends first (kill_after < 0: never).
Outcome launch(const std::string& sim, const std::vector<std::string>& args, const std::string& fault,
               std::chrono::milliseconds kill_after) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!fault.empty()) setenv("GS_FAULT", fault.c_str(), 1);
    else unsetenv("GS_FAULT");
    std::vector<char*> argv{const_cast<char*>(sim.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, STDOUT_FILENO);
    execv(sim.c_str(), argv.data());
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    if (kill_after.count() >= 0 && std::chrono::steady_clock::now() - start >= kill_after) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  Outcome o;
  o.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

std::map<std::int64_t, std::string> digests(const fs::path& run) {
  std::map<std::int64_t, std::string> out;
  for (const auto& e : fs::directory_iterator(run / "checkpoints")) {
    if (e.path().extension() != ".h5") continue;
    const auto c = gs::ckpt::read(e.path());
    out[std::get<std::int64_t>(c.root.at("cycle"))] = std::get<std::string>(c.root.at("state_digest"));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string sim;
  long kills = 6;
  unsigned seed = 1;
  fs::path work = fs::temp_directory_path() / ("gs-kill-" + std::to_string(getpid()));
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    if (k == "--sim" && a + 1 < argc) sim = argv[++a];
    else if (k == "--kills" && a + 1 < argc) kills = std::stol(argv[++a]);
    else if (k == "--seed" && a + 1 < argc) seed = static_cast<unsigned>(std::stoul(argv[++a]));
    else if (k == "--workdir" && a + 1 < argc) work = argv[++a];
    else {
      std::cerr << "usage: kill_harness --sim PATH [--kills N] [--seed S] [--workdir DIR]\n";
      return k == "--help" ? 0 : 2;
    }
  }
  if (sim.empty()) {
    std::cerr << "kill_harness: --sim PATH is required\n";
    return 2;
  }
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path config = work / "config.toml";
  std::ofstream(config) << kConfig;
  const fs::path ref = work / "reference", victim = work / "victim";

  const Outcome r = launch(sim, {"run", config.string(), "--out", ref.string(), "--quiet"}, "", std::chrono::milliseconds(-1));
  if (r.code != 0) {
    std::cerr << "kill_harness: the reference run failed with exit code " << r.code << "\n";
    return 1;
  }
  const auto reference = digests(ref);

  // Run or resume the victim, as a user would after a crash. A run killed before it wrote
  // run.toml left only empty directories: start it again.
  const auto next = [&](const std::string& fault, std::chrono::milliseconds after) {
    if (!fs::exists(victim / "run.toml")) {
      fs::remove_all(victim);
      return launch(sim, {"run", config.string(), "--out", victim.string(), "--quiet"}, fault, after);
    }
    return launch(sim, {"resume", victim.string(), "--quiet"}, fault, after);
  };

  long survived = 0, at_faults = 0, random_kills = 0, compared = 0, mismatches = 0, rounds = 0;
  bool journal_ok = true;
  // Runs the victim to its end from wherever it is; then compares it with the reference.
  const auto finish_and_compare = [&]() -> bool {
    const Outcome o = next("", std::chrono::milliseconds(-1));
    if (o.code != 0) {
      std::cerr << "kill_harness: the final resume ended with exit code " << o.code << "\n";
      return false;
    }
    ++rounds;
    const auto got = digests(victim);
    for (const auto& [cycle, d] : reference) {
      ++compared;
      const auto it = got.find(cycle);
      if (it == got.end() || it->second != d) {
        ++mismatches;
        std::cerr << "kill_harness: round " << rounds << ": cycle " << cycle << " differs from the uninterrupted run\n";
      }
    }
    if (got.size() != reference.size()) ++mismatches;
    const auto journal = gs::ckpt::read_journal(victim / "journal.jsonl");
    // Complete: no cut line, the run's end recorded, and every checkpoint named by an event
    // (its own, or the adoption a resume writes when a crash lost it).
    bool ended = false;
    std::set<std::string> named;
    for (const auto& e : journal.events) {
      ended = ended || e.type == "run_finished";
      const auto* cp = e.find("checkpoint");
      if ((e.type == "compaction_done" || e.type == "cycle_completed" || e.type == "checkpoint_adopted") && cp)
        named.insert(std::get<std::string>(*cp));
    }
    std::size_t unnamed = 0;
    for (const auto& [cycle, d] : got) {
      char name[40];
      std::snprintf(name, sizeof name, "checkpoints/cycle-%04lld.h5", static_cast<long long>(cycle));
      unnamed += named.count(name) ? 0 : 1;
    }
    const bool ok = !journal.truncated_tail && ended && unnamed == 0;
    if (!ok) {
      std::cerr << "kill_harness: round " << rounds << ": journal " << (journal.truncated_tail ? "has a cut last line" : "")
                << (ended ? "" : " has no run_finished") << ", " << unnamed << " checkpoints unnamed; kept in "
                << (work / ("journal-round-" + std::to_string(rounds) + ".jsonl")).string() << "\n";
      fs::copy_file(victim / "journal.jsonl", work / ("journal-round-" + std::to_string(rounds) + ".jsonl"));
    }
    journal_ok = journal_ok && ok;
    fs::remove_all(victim);
    return true;
  };

  // Round 1, fault points: each fires on its N-th pass within one process.
  for (const char* fault : {"checkpoint.tmp_written:2", "checkpoint.renamed:2", "journal.half_line:3",
                            "journal.half_line:2", "checkpoint.tmp_written:1"}) {
    const Outcome o = next(fault, std::chrono::milliseconds(-1));
    if (o.killed) {
      ++survived;
      ++at_faults;
    } else if (o.code != 0) {
      std::cerr << "kill_harness: run with GS_FAULT=" << fault << " ended with exit code " << o.code << "\n";
      return 1;
    }
  }
  if (!finish_and_compare()) return 1;

  // Further rounds, random instants: a fresh run killed again and again until it ends by
  // itself, until the requested number of kills is reached.
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> delay(20, 1500);
  while (random_kills < kills) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const Outcome o = next("", std::chrono::milliseconds(delay(rng)));
      if (o.killed) {
        ++survived;
        ++random_kills;
      } else if (o.code == 0) {
        break;
      } else {
        std::cerr << "kill_harness: resume after a kill ended with exit code " << o.code << "\n";
        return 1;
      }
    }
    if (!finish_and_compare()) return 1;
  }

  std::cout << "kill harness: " << survived << " kills survived (" << at_faults << " at fault points, " << random_kills
            << " at random instants) in " << rounds << " runs; " << compared << " checkpoint digests compared, "
            << mismatches << " mismatches; journals " << (journal_ok ? "complete" : "INCOMPLETE") << "\n";
  if (mismatches == 0 && journal_ok) fs::remove_all(work);
  return mismatches == 0 && journal_ok ? 0 : 1;
}
