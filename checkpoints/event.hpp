#pragma once
// One event of the run's journal (docs/CHECKPOINT.md): a protocol transition with its fields.
// A plain value type, header-only, so that the engine can report its transitions without
// linking the journal that writes them (checkpoints/journal.hpp).
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace gs::ckpt {

using EventValue = std::variant<std::int64_t, double, bool, std::string>;

struct Event {
  std::string type;  // "run_started", "packing_generated", "compaction_done", "cycle_peak",
                     // "cycle_completed", "limit_cycle_reached", "run_finished",
                     // "run_resumed", "run_failed", ...
  std::vector<std::pair<std::string, EventValue>> fields;  // in output order

  Event& with(std::string key, EventValue value) {
    fields.emplace_back(std::move(key), std::move(value));
    return *this;
  }
  const EventValue* find(const std::string& key) const {
    for (const auto& [k, v] : fields)
      if (k == key) return &v;
    return nullptr;
  }
};

}  // namespace gs::ckpt
