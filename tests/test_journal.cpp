// The event journal: one flat JSON object per line, seq continuing across restarts, values
// read back with their types and exact bits, and a cut last line survived, not fatal.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <regex>
#include <string>
#include <unistd.h>

#include "checkpoints/journal.hpp"

namespace gs::ckpt {
namespace {

namespace fs = std::filesystem;

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("gs-journal-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    file_ = dir_ / "journal.jsonl";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string text() const {
    std::ifstream in(file_, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void append_raw(const std::string& bytes) const {
    std::ofstream(file_, std::ios::binary | std::ios::app) << bytes;
  }

  fs::path dir_, file_;
};

Event cycle_completed(std::int64_t cycle) {
  return Event{"cycle_completed", {}}
      .with("cycle", cycle)
      .with("step", std::int64_t{4'812'345})
      .with("time", 12.375)
      .with("checkpoint", std::string("checkpoints/cycle-0003.h5"))
      .with("state_digest", std::string("0123456789abcdef0123456789abcdef"));
}

template <class T>
T value(const Event& e, const std::string& key) {
  const EventValue* v = e.find(key);
  if (!v) throw std::runtime_error("no field " + key);
  return std::get<T>(*v);
}

TEST_F(JournalTest, JournalCreatesTheFileAndWritesOneFlatLinePerEvent) {
  Journal j(file_);
  EXPECT_TRUE(fs::exists(file_));
  j.append(Event{"run_started", {}}.with("config", std::string("run.toml")));
  j.append(cycle_completed(1));
  const std::string t = text();
  const std::regex line(
      R"re(\{"seq":(\d+),"event":"([a-z_]+)","wall_time":"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ"(,"[a-z_]+":[^,{}\[\]]+)*\}\n)re");
  const std::size_t first_end = t.find('\n') + 1;
  EXPECT_TRUE(std::regex_match(t.substr(0, first_end), line)) << t;
  EXPECT_TRUE(std::regex_match(t.substr(first_end), line)) << t;
  EXPECT_EQ(t.find("{\"seq\":1,\"event\":\"cycle_completed\""), first_end);
  EXPECT_NE(t.find(",\"cycle\":1,\"step\":4812345,\"time\":12.375,\"checkpoint\":"), std::string::npos);
}

TEST_F(JournalTest, JournalSeqContinuesAcrossReopen) {
  {
    Journal j(file_);
    j.append(Event{"run_started", {}});
    j.append(Event{"packing_generated", {}});
  }
  {
    Journal j(file_);  // e.g. granular-sim resume
    j.append(Event{"run_resumed", {}});
  }
  const JournalRead r = read_journal(file_);
  ASSERT_EQ(r.events.size(), 3u);
  for (std::size_t k = 0; k < r.events.size(); ++k)
    EXPECT_EQ(value<std::int64_t>(r.events[k], "seq"), static_cast<std::int64_t>(k));
  EXPECT_EQ(r.events[2].type, "run_resumed");
  EXPECT_FALSE(r.truncated_tail);
}

TEST_F(JournalTest, JournalRoundTripsTypesAndEscapes) {
  const std::string awkward = "quote \" backslash \\ slash / newline \n tab \t ctrl \x01 σ_yy ✓ 🙂";
  Event e{"cycle_peak", {}};
  e.with("i_min", std::numeric_limits<std::int64_t>::min())
      .with("i_max", std::numeric_limits<std::int64_t>::max())
      .with("zero", std::int64_t{0})
      .with("whole_double", 3.0)  // must stay a double, not become an integer
      .with("tenth", 0.1)
      .with("negative_zero", -0.0)
      .with("tiny", std::numeric_limits<double>::denorm_min())
      .with("huge", std::numeric_limits<double>::max())
      .with("yes", true)
      .with("no", false)
      .with("empty", std::string())
      .with("awkward", awkward);
  {
    Journal j(file_);
    j.append(e);
  }
  const JournalRead r = read_journal(file_);
  ASSERT_EQ(r.events.size(), 1u);
  const Event& got = r.events[0];
  EXPECT_EQ(got.type, "cycle_peak");
  // seq and wall_time first, then the fields in the order given.
  ASSERT_EQ(got.fields.size(), e.fields.size() + 2);
  EXPECT_EQ(got.fields[0].first, "seq");
  EXPECT_EQ(got.fields[1].first, "wall_time");
  for (std::size_t k = 0; k < e.fields.size(); ++k) {
    const auto& [key, want] = e.fields[k];
    const auto& [got_key, have] = got.fields[k + 2];
    EXPECT_EQ(got_key, key);
    ASSERT_EQ(have.index(), want.index()) << key;
    if (const auto* d = std::get_if<double>(&want))
      EXPECT_EQ(std::bit_cast<std::uint64_t>(std::get<double>(have)), std::bit_cast<std::uint64_t>(*d))
          << key;
    else
      EXPECT_EQ(have, want) << key;
  }
  // One event is one physical line, whatever the strings hold.
  const std::string t = text();
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 1);
}

// "v17"; built by insert because GCC 12 warns falsely (-Wrestrict) on "v" + std::string.
std::string numbered_key(std::size_t k) {
  std::string key = std::to_string(k);
  key.insert(0, 1, 'v');
  return key;
}

TEST_F(JournalTest, JournalDoublesRoundTripExactly) {
  std::mt19937_64 rng(7);
  std::vector<double> values;
  for (int k = 0; k < 300; ++k) {
    double d;
    do d = std::bit_cast<double>(rng()); while (!std::isfinite(d));
    values.push_back(d);
  }
  {
    Journal j(file_);
    Event e{"sample", {}};
    for (std::size_t k = 0; k < values.size(); ++k) e.with(numbered_key(k), values[k]);
    j.append(e);
  }
  const Event got = read_journal(file_).events.at(0);
  for (std::size_t k = 0; k < values.size(); ++k)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(value<double>(got, numbered_key(k))),
              std::bit_cast<std::uint64_t>(values[k]));
}

TEST_F(JournalTest, NonFiniteDoublesAreWrittenAsNullAndReadAsNaN) {
  {
    Journal j(file_);
    j.append(Event{"run_failed", {}}
                 .with("kinetic_energy", std::numeric_limits<double>::infinity())
                 .with("porosity", std::nan("")));
  }
  EXPECT_NE(text().find("\"kinetic_energy\":null,\"porosity\":null}"), std::string::npos) << text();
  const Event got = read_journal(file_).events.at(0);
  EXPECT_TRUE(std::isnan(value<double>(got, "kinetic_energy")));
  EXPECT_TRUE(std::isnan(value<double>(got, "porosity")));
}

TEST_F(JournalTest, JournalCutLastLineIsReportedNotFatal) {
  {
    Journal j(file_);
    j.append(cycle_completed(1));
    j.append(cycle_completed(2));
  }
  append_raw("{\"seq\":2,\"event\":\"cycle_comp");  // the process died mid-write
  const JournalRead r = read_journal(file_);
  EXPECT_EQ(r.events.size(), 2u);
  EXPECT_TRUE(r.truncated_tail);
  EXPECT_NE(r.problem.find(file_.string()), std::string::npos) << r.problem;
  EXPECT_NE(r.problem.find("line 3"), std::string::npos) << r.problem;
}

TEST_F(JournalTest, UnparseableLastLineWithNewlineIsReportedNotFatal) {
  Journal(file_).append(cycle_completed(1));
  append_raw("{\"seq\":1,\"event\":\n");
  const JournalRead r = read_journal(file_);
  EXPECT_EQ(r.events.size(), 1u);
  EXPECT_TRUE(r.truncated_tail);
}

TEST_F(JournalTest, ReopeningCutsAnIncompleteLastLineAndContinues) {
  Journal(file_).append(cycle_completed(1));
  append_raw("{\"seq\":1,\"ev");
  Journal j(file_);
  j.append(cycle_completed(2));
  const JournalRead r = read_journal(file_);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_FALSE(r.truncated_tail);
  EXPECT_EQ(value<std::int64_t>(r.events[1], "seq"), 1);
}

TEST_F(JournalTest, BadLineInTheMiddleIsFatalNamingFileAndLine) {
  Journal j(file_);
  j.append(cycle_completed(1));
  append_raw("not json at all\n");
  j.append(cycle_completed(2));
  try {
    read_journal(file_);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file_.string()), std::string::npos) << what;
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;
  }
}

TEST_F(JournalTest, ReservedOrRepeatedFieldNamesAreRefused) {
  Journal j(file_);
  EXPECT_THROW(j.append(Event{"x", {}}.with("seq", std::int64_t{5})), std::runtime_error);
  EXPECT_THROW(j.append(Event{"x", {}}.with("a", true).with("a", false)), std::runtime_error);
  EXPECT_TRUE(text().empty());
}

TEST_F(JournalTest, InvalidUtf8IsRefusedAndWritesNothing) {
  Journal j(file_);
  EXPECT_THROW(j.append(Event{"x", {}}.with("note", std::string("\xff\xfe"))), std::runtime_error);
  EXPECT_TRUE(text().empty());
  j.append(Event{"y", {}});
  EXPECT_EQ(value<std::int64_t>(read_journal(file_).events.at(0), "seq"), 0);
}

TEST_F(JournalTest, MissingJournalIsAnErrorNamingTheFile) {
  try {
    read_journal(file_);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file_.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gs::ckpt
