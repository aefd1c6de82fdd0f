#pragma once
// The project's one JSON library: the rapidjson that cereal bundles (Debian's libcereal-dev),
// configured by cereal's archive header so that every use in the program agrees (assertions
// throw instead of aborting). Every JSON file and line the programs write goes through the
// writers below: the journal, summary.json, sweep.json, the configuration, the integrator
// comparison.
#include <cereal/archives/json.hpp>
#if __has_include(<cereal/external/rapidjson/prettywriter.h>)
#include <cereal/external/rapidjson/document.h>
#include <cereal/external/rapidjson/error/en.h>
#include <cereal/external/rapidjson/prettywriter.h>
#include <cereal/external/rapidjson/stringbuffer.h>
#include <cereal/external/rapidjson/writer.h>
#else
#include <rapidjson/document.h>
#include <rapidjson/error/en.h>
#include <rapidjson/prettywriter.h>
#include <rapidjson/stringbuffer.h>
#include <rapidjson/writer.h>
#endif

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace gs::json {

#if defined(CEREAL_RAPIDJSON_NAMESPACE)
namespace rj = CEREAL_RAPIDJSON_NAMESPACE;
#else
namespace rj = RAPIDJSON_NAMESPACE;
#endif

// Indented, for files people read. Default flags: Debian's rapidjson 1.1 PrettyWriter does not
// compile with others.
using PrettyWriter = rj::PrettyWriter<rj::StringBuffer>;
// One line, strict UTF-8 (a journal line must be valid JSON for any reader: jq, Python).
using LineWriter =
    rj::Writer<rj::StringBuffer, rj::UTF8<>, rj::UTF8<>, rj::CrtAllocator, rj::kWriteValidateEncodingFlag>;

template <class W>
void string(W& w, std::string_view s) {
  w.String(s.data(), static_cast<rj::SizeType>(s.size()));
}
template <class W>
void key(W& w, std::string_view s) {
  w.Key(s.data(), static_cast<rj::SizeType>(s.size()));
}
// JSON has no NaN or infinity: a missing or undefined number is null.
template <class W>
void number(W& w, double v) {
  if (std::isfinite(v)) w.Double(v);
  else w.Null();
}
template <class W>
void integer(W& w, std::int64_t v) {
  w.Int64(v);
}

// A member of the object being written: its key, then its value.
template <class W>
void field(W& w, std::string_view k, std::string_view v) {
  key(w, k);
  string(w, v);
}
template <class W>
void field(W& w, std::string_view k, std::int64_t v) {
  key(w, k);
  integer(w, v);
}
template <class W>
void number_field(W& w, std::string_view k, double v) {
  key(w, k);
  number(w, v);
}

}  // namespace gs::json
