// The checkpoint contract (docs/CHECKPOINT.md): round trips are exact, the digest sees
// every byte, equal content gives equal files, and every damaged or foreign file is refused
// with a message that names the file and the object.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <unistd.h>

#include "checkpoints/checkpoint.hpp"

namespace gs::ckpt {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// A realistic checkpoint: the schema of docs/CHECKPOINT.md with deterministic values.

std::vector<double> uniform(std::mt19937_64& rng, std::size_t n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

std::vector<std::int64_t> iota(std::size_t n) {
  std::vector<std::int64_t> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<std::int64_t>(k);
  return v;
}

Group grains(std::mt19937_64& rng, std::size_t n) {
  Group g;
  g.columns["id"] = iota(n);
  for (const char* name : {"x", "y"}) g.columns[name] = uniform(rng, n, 0.0, 0.05);
  for (const char* name : {"vx", "vy", "omega", "fx", "fy", "torque"})
    g.columns[name] = uniform(rng, n, -1e-3, 1e-3);
  g.columns["radius"] = uniform(rng, n, 5e-4, 1.5e-3);
  g.columns["mass"] = uniform(rng, n, 1e-3, 5e-3);
  g.columns["inertia"] = uniform(rng, n, 1e-10, 5e-9);
  g.columns["wall_spring_bottom"] = std::vector<double>(n, 0.0);
  g.columns["wall_spring_top"] = std::vector<double>(n, 0.0);
  return g;
}

// Contact pairs (i<j, sorted) with the given per-contact double columns.
Group contacts(std::mt19937_64& rng, std::size_t n_grains, std::size_t n,
               std::initializer_list<const char*> names) {
  Group g;
  std::vector<std::int64_t> i(n), j(n);
  for (std::size_t k = 0; k < n; ++k) {
    i[k] = static_cast<std::int64_t>(k / 2 % (n_grains - 1));
    j[k] = i[k] + 1 + static_cast<std::int64_t>(k % 2);
  }
  g.columns["i"] = i;
  g.columns["j"] = j;
  for (const char* name : names) g.columns[name] = uniform(rng, n, -1.0, 1.0);
  return g;
}

Checkpoint realistic(std::size_t n = 1000, bool with_peak = true) {
  std::mt19937_64 rng(20261213);
  Checkpoint c;
  c.root["producer"] = std::string("granular-solids 0.1.0");
  c.root["run_id"] = std::string("poly0.2-mu0.3-p07");
  c.root["cycle"] = std::int64_t{3};
  c.root["step"] = std::int64_t{4'812'345};
  c.root["time"] = 12.375;
  c.root["config"] = std::string("[packing]\ngrains = 1000\npolydispersity = 0.2\n");

  c.groups["state/grains"] = grains(rng, n);
  c.groups["state/grains"].units = {{"x", "m"}, {"y", "m"}, {"vx", "m/s"}, {"mass", "kg/m"}, {"inertia", "kg m"}};
  c.groups["state/contacts"] = contacts(rng, n, 2 * n, {"spring"});
  Group& walls = c.groups["state/walls"];
  for (const char* name : {"width", "y_bottom", "y_top", "v_bottom", "v_top", "force_bottom_x",
                           "force_bottom_y", "force_top_x", "force_top_y"})
    walls.attributes[name] = uniform(rng, 1, 0.0, 1.0)[0];
  Group& protocol = c.groups["state/protocol"];
  protocol.attributes["phase"] = std::string("loading");
  protocol.attributes["cycle"] = std::int64_t{3};
  protocol.attributes["step"] = std::int64_t{4'812'345};
  protocol.attributes["time"] = 12.375;
  protocol.attributes["dt"] = 2.5e-6;
  protocol.attributes["friction"] = 0.3;
  protocol.attributes["rng_state"] = std::string("13 7 42 99");
  // More than 8 attributes: HDF5 then switches to dense (heap) attribute storage, which
  // must be as deterministic as the compact one.
  protocol.attributes["height0"] = 0.061;
  protocol.attributes["strain_rate"] = 0.02;
  protocol.attributes["phase_step"] = std::int64_t{1234};
  protocol.attributes["branch_steps"] = std::int64_t{400'000};
  protocol.columns["loop_eps"] = uniform(rng, 50, 0.0, 0.1);
  protocol.columns["loop_sigma_yy"] = uniform(rng, 50, 0.0, 1e5);

  Group& samples = c.groups["samples"];
  samples.columns["step"] = iota(200);
  samples.columns["phase"] = std::vector<std::int64_t>(200, 1);
  for (const char* name : {"time", "eps_yy", "sigma_xx", "sigma_yy", "sigma_xy", "wall_force_bottom",
                           "wall_force_top", "porosity", "coordination", "kinetic_energy"})
    samples.columns[name] = uniform(rng, 200, 0.0, 1.0);

  if (with_peak) {
    Group& peak = c.groups["peak"];
    for (const char* name : {"time", "eps_yy", "sigma_xx", "sigma_yy", "sigma_xy", "mean_radius"})
      peak.attributes[name] = uniform(rng, 1, 0.0, 1.0)[0];
    peak.attributes["step"] = std::int64_t{4'800'000};
    Group& pg = c.groups["peak/grains"];
    pg.columns["id"] = iota(n);
    for (const char* name : {"x", "y", "radius"}) pg.columns[name] = uniform(rng, n, 0.0, 0.05);
    c.groups["peak/contacts"] =
        contacts(rng, n, 2 * n,
                 {"normal_force", "tangential_force", "overlap", "branch_x", "branch_y", "normal_x",
                  "normal_y"});
    Group& wc = c.groups["peak/wall_contacts"];
    wc.columns["grain"] = std::vector<std::int64_t>{0, 5, 17};
    wc.columns["wall"] = std::vector<std::int64_t>{0, 0, 1};
    for (const char* name : {"normal_force", "tangential_force", "overlap"})
      wc.columns[name] = uniform(rng, 3, 0.0, 1.0);
  }
  return c;
}

// What write_atomic adds, so that an in-memory checkpoint can be compared with a read one.
Checkpoint as_written(Checkpoint c) {
  c.root["format"] = std::string(kFormatName);
  c.root["format_version"] = kFormatVersion;
  c.root["state_digest"] = digest(c);
  return c;
}

// ---------------------------------------------------------------------------------------
// Helpers

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("gs-ckpt-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// Bitwise equality: NaN payloads, -0.0 and subnormals must survive, not just compare equal.
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), 8 * a.size()) == 0);
}

bool same_bits(const Attribute& a, const Attribute& b) {
  if (a.index() != b.index()) return false;
  if (const auto* d = std::get_if<double>(&a))
    return std::bit_cast<std::uint64_t>(*d) == std::bit_cast<std::uint64_t>(std::get<double>(b));
  return a == b;
}

void expect_same_attributes(const std::map<std::string, Attribute>& a,
                            const std::map<std::string, Attribute>& b, const std::string& where) {
  ASSERT_EQ(a.size(), b.size()) << where;
  for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib) {
    EXPECT_EQ(ia->first, ib->first) << where;
    EXPECT_TRUE(same_bits(ia->second, ib->second)) << where << "/" << ia->first;
  }
}

void expect_same(const Checkpoint& a, const Checkpoint& b) {
  expect_same_attributes(a.root, b.root, "/");
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (auto ga = a.groups.begin(), gb = b.groups.begin(); ga != a.groups.end(); ++ga, ++gb) {
    ASSERT_EQ(ga->first, gb->first);
    expect_same_attributes(ga->second.attributes, gb->second.attributes, ga->first);
    EXPECT_EQ(ga->second.units, gb->second.units) << ga->first;
    ASSERT_EQ(ga->second.columns.size(), gb->second.columns.size()) << ga->first;
    for (auto ca = ga->second.columns.begin(), cb = gb->second.columns.begin();
         ca != ga->second.columns.end(); ++ca, ++cb) {
      ASSERT_EQ(ca->first, cb->first) << ga->first;
      ASSERT_EQ(ca->second.index(), cb->second.index()) << ga->first << "/" << ca->first;
      const bool equal = std::visit(
          [&](const auto& va) { return same_bits(va, std::get<std::decay_t<decltype(va)>>(cb->second)); },
          ca->second);
      EXPECT_TRUE(equal) << ga->first << "/" << ca->first;
    }
  }
}

// Runs f and returns the CheckpointError it must throw.
template <class F>
CheckpointError thrown_by(F&& f) {
  try {
    f();
  } catch (const CheckpointError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a CheckpointError";
  return CheckpointError("", "", "none");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Raw HDF5 surgery for the damaged-file tests, with HDF5's own error printing off.
struct RawFile {
  explicit RawFile(const fs::path& p) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    id = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  }
  ~RawFile() { H5Fclose(id); }
  hid_t id;
};

void replace_int64_attribute(hid_t loc, const char* name, std::int64_t value) {
  H5Adelete(loc, name);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(loc, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &value);
  H5Aclose(a);
  H5Sclose(space);
}

// ---------------------------------------------------------------------------------------
// Round trips

TEST_F(CheckpointTest, RoundTripPreservesEveryColumnAndAttributeBitForBit) {
  Checkpoint c = realistic();
  // Values that a text or lossy path would not keep.
  auto& x = std::get<std::vector<double>>(c.groups["state/grains"].columns["x"]);
  x[0] = -0.0;
  x[1] = std::numeric_limits<double>::denorm_min();
  x[2] = std::numeric_limits<double>::infinity();
  x[3] = std::bit_cast<double>(std::uint64_t{0x7ff8'0000'dead'beefULL});  // NaN with payload
  x[4] = std::numeric_limits<double>::max();
  c.groups["state/grains"].columns["id"] =
      std::vector<std::int64_t>(1000, std::numeric_limits<std::int64_t>::min());
  c.root["config"] = std::string("title = \"σ_yy – ünïcode\"\n# ✓\n");

  write_atomic(c, dir_ / "cycle-0003.h5");
  expect_same(read(dir_ / "cycle-0003.h5"), as_written(c));
}

TEST_F(CheckpointTest, ZeroLengthColumnsRoundTrip) {
  Checkpoint c = realistic(10, false);
  c.groups["state/contacts"].columns = {{"i", std::vector<std::int64_t>{}},
                                        {"j", std::vector<std::int64_t>{}},
                                        {"spring", std::vector<double>{}}};
  write_atomic(c, dir_ / "cycle-0000.h5");
  const Checkpoint r = read(dir_ / "cycle-0000.h5");
  EXPECT_TRUE(r.group("state/contacts").doubles("spring", "/state/contacts").empty());
  expect_same(r, as_written(c));
}

TEST_F(CheckpointTest, EmptyLeafGroupSurvivesAndParentGroupsAreImplied) {
  Checkpoint c = realistic(10, false);
  c.groups["state/empty"] = Group{};
  write_atomic(c, dir_ / "c.h5");
  const Checkpoint r = read(dir_ / "c.h5");
  EXPECT_EQ(r.groups.count("state/empty"), 1u);
  EXPECT_EQ(r.groups.count("state"), 0u);  // only a parent: implied by its children
  expect_same(r, as_written(c));
}

TEST_F(CheckpointTest, ColumnsAreLittleEndianContiguousAndStringsVariableLengthUtf8) {
  write_atomic(realistic(10), dir_ / "c.h5");
  RawFile f(dir_ / "c.h5");
  const hid_t x = H5Dopen2(f.id, "/state/grains/x", H5P_DEFAULT);
  const hid_t id = H5Dopen2(f.id, "/state/grains/id", H5P_DEFAULT);
  const hid_t xt = H5Dget_type(x), idt = H5Dget_type(id);
  EXPECT_GT(H5Tequal(xt, H5T_IEEE_F64LE), 0);
  EXPECT_GT(H5Tequal(idt, H5T_STD_I64LE), 0);
  const hid_t dcpl = H5Dget_create_plist(x);
  EXPECT_EQ(H5Pget_layout(dcpl), H5D_CONTIGUOUS);
  const hid_t a = H5Aopen(f.id, "config", H5P_DEFAULT);
  const hid_t at = H5Aget_type(a);
  EXPECT_GT(H5Tis_variable_str(at), 0);
  EXPECT_EQ(H5Tget_cset(at), H5T_CSET_UTF8);
  H5Tclose(at), H5Aclose(a), H5Pclose(dcpl), H5Tclose(xt), H5Tclose(idt), H5Dclose(x), H5Dclose(id);
}

TEST_F(CheckpointTest, FixedLengthStringAttributesAreAccepted) {
  write_atomic(realistic(10), dir_ / "c.h5");
  {
    // Rewrite producer as a fixed-length, space-padded string (as Fortran writers do).
    RawFile f(dir_ / "c.h5");
    H5Adelete(f.id, "producer");
    const std::string text = "granular-solids 0.1.0   ";
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, text.size());
    H5Tset_strpad(t, H5T_STR_SPACEPAD);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f.id, "producer", t, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, text.data());
    H5Aclose(a), H5Sclose(space), H5Tclose(t);
  }
  seal(dir_ / "c.h5");  // an edit on purpose: re-sealed
  // Same text, so the digest still matches.
  EXPECT_EQ(read(dir_ / "c.h5").root.at("producer"), Attribute(std::string("granular-solids 0.1.0")));
}

// ---------------------------------------------------------------------------------------
// Digest

TEST_F(CheckpointTest, DigestIgnoresStoredDigestButSeesEveryByte) {
  const Checkpoint c = realistic(50);
  const std::string d = digest(c);
  ASSERT_EQ(d.size(), 32u);
  EXPECT_EQ(d.find_first_not_of("0123456789abcdef"), std::string::npos);

  Checkpoint stamped = c;
  stamped.root["state_digest"] = std::string("anything");
  EXPECT_EQ(digest(stamped), d);

  // Every bit of one double column changes the digest.
  for (int bit = 0; bit < 64; ++bit) {
    Checkpoint m = c;
    auto& v = std::get<std::vector<double>>(m.groups["state/grains"].columns["vx"]);
    v[17] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(v[17]) ^ (std::uint64_t{1} << bit));
    EXPECT_NE(digest(m), d) << "bit " << bit;
  }
  auto changed = [&](auto edit) {
    Checkpoint m = c;
    edit(m);
    return digest(m) != d;
  };
  EXPECT_TRUE(changed([](Checkpoint& m) { m.root["step"] = std::int64_t{4'812'346}; }));
  EXPECT_TRUE(changed([](Checkpoint& m) { m.root["time"] = std::int64_t{12}; }));
  EXPECT_TRUE(changed([](Checkpoint& m) { m.root["config"] = std::string("x"); }));
  EXPECT_TRUE(changed([](Checkpoint& m) { m.groups["state/walls"].attributes["width"] = 0.0; }));
  EXPECT_TRUE(changed([](Checkpoint& m) {
    auto& g = m.groups["state/grains"].columns;
    g["x2"] = g["x"];
    g.erase("x");
  }));
  // Same bits, other type: the type tag is part of the stream.
  EXPECT_TRUE(changed([](Checkpoint& m) {
    auto& col = m.groups["samples"].columns["step"];
    const auto& ints = std::get<std::vector<std::int64_t>>(col);
    std::vector<double> as_doubles(ints.size());
    std::memcpy(as_doubles.data(), ints.data(), 8 * ints.size());
    col = as_doubles;
  }));
  // A column moved from one group to another.
  EXPECT_TRUE(changed([](Checkpoint& m) {
    m.groups["state/contacts"].columns["omega"] = m.groups["state/grains"].columns["omega"];
    m.groups["state/grains"].columns.erase("omega");
  }));
  // The last element of a column cannot slide into the next item.
  EXPECT_TRUE(changed([](Checkpoint& m) {
    std::get<std::vector<double>>(m.groups["state/grains"].columns["x"]).pop_back();
  }));
}

// Pins the canonical stream: changing it would make every stored checkpoint unreadable.
// The value was computed independently from docs/CHECKPOINT.md's Python definition.
TEST_F(CheckpointTest, DigestOfAFixedCheckpointNeverChanges) {
  Checkpoint c;
  c.root["cycle"] = std::int64_t{0};
  c.root["time"] = 0.5;
  c.root["producer"] = std::string("gs");
  c.groups["state/grains"].columns["x"] = std::vector<double>{1.0, -2.5};
  c.groups["state/grains"].columns["id"] = std::vector<std::int64_t>{0, 7};
  c.groups["state/walls"].attributes["width"] = 0.04;
  c.groups["state/empty"] = Group{};
  EXPECT_EQ(digest(c), "d80e39ec513969c9583fb71dcee2616b");
}

// A column's unit is content: the digest sees it, after its column. A checkpoint without
// units (format 1) keeps the stream it always had (the pinned value above).
TEST_F(CheckpointTest, DigestSeesEveryUnitAndNothingWhereThereIsNone) {
  Checkpoint c = realistic(20);
  const std::string d = digest(c);
  const auto changed = [&](auto edit) {
    Checkpoint m = c;
    edit(m);
    return digest(m) != d;
  };
  EXPECT_TRUE(changed([](Checkpoint& m) { m.groups["state/grains"].units["x"] = "mm"; }));
  EXPECT_TRUE(changed([](Checkpoint& m) { m.groups["state/grains"].units.erase("x"); }));
  EXPECT_TRUE(changed([](Checkpoint& m) { m.groups["state/grains"].units["radius"] = "m"; }));
  // The same text as a unit or as an attribute: different items.
  EXPECT_TRUE(changed([](Checkpoint& m) {
    m.groups["state/grains"].units.erase("x");
    m.groups["state/grains"].attributes["x"] = std::string("m");
  }));
  // A unit of a column that does not exist is not content (write_atomic refuses it).
  EXPECT_FALSE(changed([](Checkpoint& m) { m.groups["state/grains"].units["nothing"] = "m"; }));
}

// Pins the stream of units: the value was computed independently from docs/CHECKPOINT.md's
// item definition (python3-xxhash).
TEST_F(CheckpointTest, DigestOfAFixedCheckpointWithUnitsNeverChanges) {
  Checkpoint c;
  c.root["cycle"] = std::int64_t{0};
  c.root["time"] = 0.5;
  c.root["time_units"] = std::string("s");
  c.groups["state/grains"].columns["x"] = std::vector<double>{1.0, -2.5};
  c.groups["state/grains"].columns["id"] = std::vector<std::int64_t>{0, 7};
  c.groups["state/grains"].units = {{"x", "m"}, {"id", "1"}};
  EXPECT_EQ(digest(c), "265de8c6ee8c3fbf8304061776e455e0");
}

TEST_F(CheckpointTest, UnitsAreStringAttributesOfTheirDatasets) {
  Checkpoint c = realistic(10);
  write_atomic(c, dir_ / "c.h5");
  {
    const hid_t f = H5Fopen((dir_ / "c.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t x = H5Dopen2(f, "/state/grains/x", H5P_DEFAULT);
    const hid_t a = H5Aopen(x, "units", H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    EXPECT_GT(H5Tis_variable_str(t), 0);
    EXPECT_EQ(H5Tget_cset(t), H5T_CSET_UTF8);
    H5Tclose(t), H5Aclose(a), H5Dclose(x);
    const hid_t radius = H5Dopen2(f, "/state/grains/radius", H5P_DEFAULT);
    EXPECT_EQ(H5Aexists(radius, "units"), 0);  // none given, none written
    H5Dclose(radius), H5Fclose(f);
  }
  const Checkpoint r = read(dir_ / "c.h5");
  EXPECT_EQ(r.group("state/grains").unit("x"), "m");
  EXPECT_EQ(r.group("state/grains").unit("radius"), "");
}

TEST_F(CheckpointTest, AttributeUnitsAreTheirCompanionAttributes) {
  Group g;
  g.attributes["width"] = 0.04;
  g.attributes["width_units"] = std::string("m");
  g.attributes["cycle"] = std::int64_t{3};
  EXPECT_EQ(g.unit("width"), "m");
  EXPECT_EQ(g.unit("cycle"), "");
}

TEST_F(CheckpointTest, UnitOfAMissingColumnIsRefusedOnWrite) {
  Checkpoint c = realistic(10, false);
  c.groups["state/grains"].units["nothing"] = "m";
  const CheckpointError e = thrown_by([&] { write_atomic(c, dir_ / "c.h5"); });
  EXPECT_EQ(e.object(), "dataset /state/grains/nothing");
  EXPECT_FALSE(fs::exists(dir_ / "c.h5"));
}

TEST_F(CheckpointTest, UnitsAttributeThatIsNotAStringIsRefusedNamingIt) {
  const fs::path path = dir_ / "c.h5";
  write_atomic(realistic(10, false), path);
  {
    RawFile f(path);
    const hid_t x = H5Dopen2(f.id, "/state/grains/x", H5P_DEFAULT);
    replace_int64_attribute(x, "units", 1);
    H5Dclose(x);
  }
  seal(path);
  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.object(), "attribute /state/grains/x/units");
  EXPECT_TRUE(contains(e.what(), "expected a string, found int64")) << e.what();
}

TEST_F(CheckpointTest, OtherAttributesOfADatasetAreIgnored) {
  const fs::path path = dir_ / "c.h5";
  const Checkpoint c = realistic(10, false);
  write_atomic(c, path);
  {
    RawFile f(path);
    const hid_t x = H5Dopen2(f.id, "/state/grains/x", H5P_DEFAULT);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(x, "long_name", H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    const std::int64_t one = 1;
    H5Awrite(a, H5T_NATIVE_INT64, &one);
    H5Aclose(a), H5Sclose(space), H5Dclose(x);
  }
  seal(path);
  expect_same(read(path), as_written(c));
}

TEST_F(CheckpointTest, StoredDigestEqualsDigestOfTheContent) {
  const Checkpoint c = realistic(20);
  write_atomic(c, dir_ / "c.h5");
  const Checkpoint r = read(dir_ / "c.h5");
  EXPECT_EQ(std::get<std::string>(r.root.at("state_digest")), digest(as_written(c)));
  EXPECT_EQ(std::get<std::string>(r.root.at("format")), kFormatName);
  EXPECT_EQ(std::get<std::int64_t>(r.root.at("format_version")), kFormatVersion);
}

// ---------------------------------------------------------------------------------------
// Files

TEST_F(CheckpointTest, SameContentGivesByteIdenticalFiles) {
  const Checkpoint c = realistic();
  write_atomic(c, dir_ / "a.h5");
  write_atomic(c, dir_ / "b.h5");
  const std::string a = bytes_of(dir_ / "a.h5");
  EXPECT_GT(a.size(), 100'000u);
  EXPECT_TRUE(a == bytes_of(dir_ / "b.h5"));
}

TEST_F(CheckpointTest, WriteLeavesNoTemporaryFileBehind) {
  write_atomic(realistic(10), dir_ / "cycle-0001.h5");
  EXPECT_TRUE(fs::exists(dir_ / "cycle-0001.h5"));
  EXPECT_FALSE(fs::exists(dir_ / "cycle-0001.h5.tmp"));
}

TEST_F(CheckpointTest, RewriteReplacesThePreviousFile) {
  Checkpoint c = realistic(10);
  write_atomic(c, dir_ / "c.h5");
  c.root["step"] = std::int64_t{99};
  write_atomic(c, dir_ / "c.h5");
  EXPECT_EQ(std::get<std::int64_t>(read(dir_ / "c.h5").root.at("step")), 99);
}

TEST_F(CheckpointTest, FailedWriteLeavesPreviousFileIntact) {
  const fs::path path = dir_ / "cycle-0002.h5";
  write_atomic(realistic(10), path);
  const std::string before = bytes_of(path);

  // The temporary name is taken by a directory: HDF5 cannot create the file (even as root).
  fs::create_directory(dir_ / "cycle-0002.h5.tmp");
  const CheckpointError e = thrown_by([&] { write_atomic(realistic(20), path); });
  EXPECT_EQ(e.file(), path.string());
  EXPECT_EQ(bytes_of(path), before);
  EXPECT_NO_THROW(read(path));
  EXPECT_TRUE(fs::is_directory(dir_ / "cycle-0002.h5.tmp"));  // not ours to remove
}

TEST_F(CheckpointTest, FailureHalfwayThroughRemovesTheTemporaryFile) {
  const fs::path path = dir_ / "cycle-0002.h5";
  write_atomic(realistic(10), path);
  const std::string before = bytes_of(path);

  Checkpoint bad = realistic(10);
  bad.groups["state/protocol"].attributes["rng_state"] = std::string("a\0b", 3);
  const CheckpointError e = thrown_by([&] { write_atomic(bad, path); });
  EXPECT_EQ(e.object(), "attribute /state/protocol/rng_state");
  EXPECT_FALSE(fs::exists(dir_ / "cycle-0002.h5.tmp"));
  EXPECT_EQ(bytes_of(path), before);
}

TEST_F(CheckpointTest, WriteIntoMissingDirectoryNamesTheFile) {
  const fs::path path = dir_ / "no-such-dir" / "c.h5";
  const CheckpointError e = thrown_by([&] { write_atomic(realistic(10), path); });
  EXPECT_TRUE(contains(e.what(), path.string())) << e.what();
}

// ---------------------------------------------------------------------------------------
// Refusing damaged, foreign and future files

TEST_F(CheckpointTest, FlippedByteInDatasetIsRefusedNamingTheFile) {
  const fs::path path = dir_ / "cycle-0003.h5";
  write_atomic(realistic(), path);

  // Locate the data of a large double column and flip one byte in its middle.
  haddr_t offset = HADDR_UNDEF;
  hsize_t size = 0;
  {
    RawFile f(path);
    const hid_t d = H5Dopen2(f.id, "/state/grains/vx", H5P_DEFAULT);
    offset = H5Dget_offset(d);
    size = H5Dget_storage_size(d);
    H5Dclose(d);
  }
  seal(path);  // an edit on purpose: re-sealed, so the deeper checks are reached
  ASSERT_NE(offset, HADDR_UNDEF);
  ASSERT_EQ(size, 8000u);
  std::string bytes = bytes_of(path);
  bytes[offset + size / 2 + 3] ^= 0x10;
  put_bytes(path, bytes);

  // The seal catches the damage before HDF5 reads the file...
  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.file(), path.string());
  EXPECT_TRUE(contains(e.what(), "do not match the seal")) << e.what();
  EXPECT_TRUE(contains(e.what(), path.string())) << e.what();
  // ...and a damaged file sealed anew (a careless repair) still fails the content digest.
  seal(path);
  const CheckpointError again = thrown_by([&] { read(path); });
  EXPECT_TRUE(contains(again.what(), "digest mismatch: stored ")) << again.what();
}

TEST_F(CheckpointTest, TruncatedFileIsRefused) {
  const fs::path path = dir_ / "cycle-0003.h5";
  write_atomic(realistic(), path);
  std::string bytes = bytes_of(path);
  put_bytes(path, bytes.substr(0, bytes.size() / 2));

  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.file(), path.string());
}

TEST_F(CheckpointTest, MissingFileIsRefusedNamingTheFile) {
  const fs::path path = dir_ / "cycle-0042.h5";
  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.file(), path.string());
  EXPECT_TRUE(contains(e.what(), "No such file")) << e.what();
}

TEST_F(CheckpointTest, FileThatIsNotHdf5IsRefused) {
  put_bytes(dir_ / "c.h5", "this is not HDF5\n");
  EXPECT_THROW(read(dir_ / "c.h5"), CheckpointError);
}

TEST_F(CheckpointTest, ForeignHdf5FileIsRefusedAsNotACheckpoint) {
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t f = H5Fcreate((dir_ / "other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
  }
  const CheckpointError e = thrown_by([&] { read(dir_ / "other.h5"); });
  EXPECT_EQ(e.object(), "seal");
  EXPECT_TRUE(contains(e.what(), "not a granular-solids checkpoint")) << e.what();
}

TEST_F(CheckpointTest, FutureFormatVersionIsRefused) {
  const fs::path path = dir_ / "c.h5";
  write_atomic(realistic(10), path);
  {
    RawFile f(path);
    replace_int64_attribute(f.id, "format_version", kFormatVersion + 1);
  }
  seal(path);  // an edit on purpose: re-sealed, so the deeper checks are reached
  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.object(), "attribute /format_version");
  EXPECT_TRUE(contains(e.what(), "unsupported format version " + std::to_string(kFormatVersion + 1) +
                                     " (this build reads 1.." + std::to_string(kFormatVersion) + ")"))
      << e.what();
}

TEST_F(CheckpointTest, ChangedAttributeIsRefusedByTheDigest) {
  const fs::path path = dir_ / "c.h5";
  write_atomic(realistic(10), path);
  {
    RawFile f(path);
    replace_int64_attribute(f.id, "step", 1);
  }
  seal(path);  // an edit on purpose: re-sealed, so the deeper checks are reached
  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.object(), "attribute /state_digest");
}

TEST_F(CheckpointTest, DatasetOfUnexpectedRankIsRefusedNamingIt) {
  const fs::path path = dir_ / "c.h5";
  write_atomic(realistic(10), path);
  {
    RawFile f(path);
    const hsize_t dims[2] = {10, 2};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t d = H5Dcreate2(f.id, "/state/grains/xy", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(d), H5Sclose(space);
  }
  seal(path);  // an edit on purpose: re-sealed, so the deeper checks are reached
  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.object(), "dataset /state/grains/xy");
  EXPECT_TRUE(contains(e.what(), "expected 1-D float64 or int64, found 2-D float64")) << e.what();
}

// Regression (fuzzing): a damaged header claiming an enormous column made the reader allocate
// what it claimed. A contiguous dataset of 1e12 doubles whose storage was never written
// claims 8 TB in a file of a few kB: refused before any allocation.
TEST_F(CheckpointTest, ColumnClaimingMoreThanTheFileHoldsIsRefusedBeforeAllocating) {
  const fs::path path = dir_ / "c.h5";
  write_atomic(realistic(10), path);
  {
    RawFile f(path);
    const hsize_t dims[1] = {1'000'000'000'000ULL};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_LATE);
    const hid_t d = H5Dcreate2(f.id, "/state/grains/huge", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ASSERT_GE(d, 0);
    H5Dclose(d), H5Pclose(dcpl), H5Sclose(space);
  }
  seal(path);
  ASSERT_LT(fs::file_size(path), 1u << 20);
  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.object(), "dataset /state/grains/huge");
  EXPECT_TRUE(contains(e.what(), "more than the")) << e.what();
}

TEST_F(CheckpointTest, DatasetOfUnexpectedTypeIsRefusedNamingIt) {
  const fs::path path = dir_ / "c.h5";
  write_atomic(realistic(10), path);
  {
    RawFile f(path);
    const hsize_t dims[1] = {10};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t d = H5Dcreate2(f.id, "/samples/flag", H5T_STD_I32LE, space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(d), H5Sclose(space);
  }
  seal(path);  // an edit on purpose: re-sealed, so the deeper checks are reached
  const CheckpointError e = thrown_by([&] { read(path); });
  EXPECT_EQ(e.object(), "dataset /samples/flag");
  EXPECT_TRUE(contains(e.what(), "found 1-D int32")) << e.what();
}

// ---------------------------------------------------------------------------------------
// Typed access

TEST_F(CheckpointTest, MissingDatasetErrorNamesTheDataset) {
  Checkpoint c = realistic(10);
  c.groups["state/grains"].columns.erase("omega");
  write_atomic(c, dir_ / "c.h5");
  const Checkpoint r = read(dir_ / "c.h5");
  const CheckpointError e =
      thrown_by([&] { r.group("state/grains").doubles("omega", "/state/grains"); });
  EXPECT_EQ(e.object(), "dataset /state/grains/omega");
  EXPECT_TRUE(contains(e.what(), "missing")) << e.what();
}

TEST_F(CheckpointTest, WrongTypeErrorNamesTheObjectAndBothTypes) {
  const Checkpoint c = realistic(10);
  const Group& g = c.group("state/grains");
  const CheckpointError col = thrown_by([&] { g.doubles("id", "/state/grains"); });
  EXPECT_EQ(col.object(), "dataset /state/grains/id");
  EXPECT_TRUE(contains(col.what(), "expected 1-D float64, found 1-D int64")) << col.what();

  const Group& p = c.group("state/protocol");
  const CheckpointError attr = thrown_by([&] { p.integer("phase", "/state/protocol"); });
  EXPECT_EQ(attr.object(), "attribute /state/protocol/phase");
  EXPECT_TRUE(contains(attr.what(), "expected scalar int64, found string")) << attr.what();
}

TEST_F(CheckpointTest, TypedAccessReturnsStoredValues) {
  const Checkpoint c = realistic(10);
  const Group& walls = c.group("state/walls");
  EXPECT_EQ(walls.real("width", "/state/walls"), std::get<double>(walls.attributes.at("width")));
  const Group& protocol = c.group("state/protocol");
  EXPECT_EQ(protocol.integer("cycle", "/state/protocol"), 3);
  EXPECT_EQ(protocol.text("phase", "/state/protocol"), "loading");
  EXPECT_EQ(c.group("state/grains").integers("id", "/state/grains").size(), 10u);
}

TEST_F(CheckpointTest, MissingGroupErrorNamesTheGroup) {
  const Checkpoint c = realistic(10, false);
  const CheckpointError e = thrown_by([&] { c.group("peak/grains"); });
  EXPECT_EQ(e.object(), "group /peak/grains");
}

}  // namespace
}  // namespace gs::ckpt
