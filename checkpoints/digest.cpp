// The state digest of a checkpoint (docs/CHECKPOINT.md "Digest"): independent of HDF5 and of
// the file's layout, so equal content means equal digest.
#include <xxhash.h>

#include <array>
#include <bit>
#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <variant>

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/names.hpp"

namespace gs::ckpt {

// Digest: XXH3-128 over a canonical, self-delimiting byte stream (docs/CHECKPOINT.md).
// Every item is  u64 name length | name bytes | u8 tag | u64 payload length | payload,
// integers little-endian. Root attributes (minus state_digest) come first, then for every
// non-empty group a 'G' item named by its path followed by its attributes and its columns
// (each column followed by a 'u' item holding its unit, when it has one), everything in
// byte-wise name order (the order of std::map).

namespace {

constexpr char kTagFloat = 'f';
constexpr char kTagInteger = 'i';
constexpr char kTagString = 's';
constexpr char kTagFloatColumn = 'F';
constexpr char kTagIntegerColumn = 'I';
constexpr char kTagGroup = 'G';
constexpr char kTagUnit = 'u';  // a column's unit, right after the column (format 2)

class DigestStream {
 public:
  DigestStream() : state_(XXH3_createState(), &XXH3_freeState) {
    if (!state_ || XXH3_128bits_reset(state_.get()) != XXH_OK) throw std::bad_alloc();
  }

  void item(const std::string& name, char tag, std::uint64_t payload_bytes) {
    u64(name.size());
    bytes(name.data(), name.size());
    bytes(&tag, 1);
    u64(payload_bytes);
  }

  void attribute(const std::string& name, const Attribute& a) {
    if (const auto* d = std::get_if<double>(&a)) {
      item(name, kTagFloat, 8);
      u64(std::bit_cast<std::uint64_t>(*d));
    } else if (const auto* i = std::get_if<std::int64_t>(&a)) {
      item(name, kTagInteger, 8);
      u64(static_cast<std::uint64_t>(*i));
    } else {
      const auto& s = std::get<std::string>(a);
      item(name, kTagString, s.size());
      bytes(s.data(), s.size());
    }
  }

  void unit(const std::string& name, const std::string& u) {
    item(name, kTagUnit, u.size());
    bytes(u.data(), u.size());
  }

  void column(const std::string& name, const Column& c) {
    std::visit(
        [&](const auto& v) {
          using T = typename std::decay_t<decltype(v)>::value_type;
          item(name, std::is_same_v<T, double> ? kTagFloatColumn : kTagIntegerColumn,
               8 * v.size());
          numbers(v);
        },
        c);
  }

  std::string hex() const {
    XXH128_canonical_t canonical;
    XXH128_canonicalFromHash(&canonical, XXH3_128bits_digest(state_.get()));
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string out;
    for (unsigned char b : canonical.digest) {
      out += kDigits[b >> 4];
      out += kDigits[b & 0xf];
    }
    return out;
  }

 private:
  void bytes(const void* p, std::size_t n) { XXH3_128bits_update(state_.get(), p, n); }

  void u64(std::uint64_t v) {
    std::array<unsigned char, 8> le;
    for (int k = 0; k < 8; ++k) le[k] = static_cast<unsigned char>(v >> (8 * k));
    bytes(le.data(), le.size());
  }

  // Columns are hashed in one call on little-endian hosts (the common case, and the hot
  // part of the digest); elsewhere element by element through u64().
  template <class T>
  void numbers(const std::vector<T>& v) {
    static_assert(sizeof(T) == 8);
    if constexpr (std::endian::native == std::endian::little) {
      bytes(v.data(), 8 * v.size());
    } else {
      for (T x : v) u64(std::bit_cast<std::uint64_t>(x));
    }
  }

  std::unique_ptr<XXH3_state_t, XXH_errorcode (*)(XXH3_state_t*)> state_;
};

}  // namespace

std::string digest(const Checkpoint& c) {
  DigestStream s;
  for (const auto& [name, a] : c.root)
    if (name != names::root::state_digest) s.attribute(name, a);
  for (const auto& [path, g] : c.groups) {
    // Empty groups carry no state; leaving them out keeps the digest of a file equal to the
    // digest of the Checkpoint it was written from, even though HDF5 has to create parent
    // groups ("state" for "state/grains") that the Checkpoint does not list.
    if (g.empty()) continue;
    s.item(path, kTagGroup, 0);
    for (const auto& [name, a] : g.attributes) s.attribute(name, a);
    for (const auto& [name, col] : g.columns) {
      s.column(name, col);
      // A unit is content: a reader converts with it. Version-1 files have none, so their
      // stream is what it always was.
      if (const auto u = g.units.find(name); u != g.units.end()) s.unit(name, u->second);
    }
  }
  return s.hex();
}

}  // namespace gs::ckpt
