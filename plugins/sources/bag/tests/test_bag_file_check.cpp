// The bag file check (src/bag_file_check.hpp) on bags written by rosbag's own writer, each
// damaged at an offset computed from its records, and the `bag` source refusing them before
// rosbag reads them.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "bag_file_check.hpp"
#include "bag_fixtures.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/testkit.hpp"

using namespace yolotag;
using namespace yolotag::bag;
using namespace yolotag::bag::testing;
using yolotag::testkit::PluginHarness;
namespace fs = std::filesystem;

namespace {

// Record ops (http://wiki.ros.org/Bags/Format/2.0).
constexpr int kMessageData = 2, kBagHeader = 3, kChunk = 5, kChunkInfo = 6, kConnection = 7;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::uint64_t get(const std::string& b, std::uint64_t at, int size) {
  std::uint64_t v = 0;
  for (int i = size - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b.at(at + i));
  return v;
}

void put(std::string& b, std::uint64_t at, std::uint64_t v, int size) {
  for (int i = 0; i < size; ++i) b.at(at + i) = static_cast<char>((v >> (8 * i)) & 0xff);
}

// A record of a valid bag, where its parts lie in the file (the test's own reading of the
// format, for computing where to damage it).
struct Rec {
  std::uint64_t pos = 0, data_pos = 0;
  std::uint32_t header_len = 0, data_len = 0;
  int op = 0;
  std::map<std::string, std::uint64_t> value_at;  // field name -> its value's offset
  std::uint64_t data_len_at() const { return data_pos - 4; }
  std::uint64_t end() const { return data_pos + data_len; }
};

Rec record_at(const std::string& b, std::uint64_t pos) {
  Rec r;
  r.pos = pos;
  r.header_len = static_cast<std::uint32_t>(get(b, pos, 4));
  for (std::uint64_t at = pos + 4; at < pos + 4 + r.header_len;) {
    const auto len = get(b, at, 4);
    const std::string field = b.substr(at + 4, len);
    const auto eq = field.find('=');
    r.value_at[field.substr(0, eq)] = at + 4 + eq + 1;
    if (field.substr(0, eq) == "op") r.op = static_cast<unsigned char>(field[eq + 1]);
    at += 4 + len;
  }
  r.data_len = static_cast<std::uint32_t>(get(b, pos + 4 + r.header_len, 4));
  r.data_pos = pos + 4 + r.header_len + 4;
  return r;
}

// The file's top-level records after the magic: bag header, chunks, index data, index.
std::vector<Rec> records(const std::string& b) {
  std::vector<Rec> out;
  for (std::uint64_t pos = 13; pos < b.size();) {
    out.push_back(record_at(b, pos));
    pos = out.back().end();
  }
  return out;
}

Rec first(const std::vector<Rec>& recs, int op) {
  for (const Rec& r : recs)
    if (r.op == op) return r;
  throw std::logic_error("no record of op " + std::to_string(op));
}

class BagFileCheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("yolotag_bag_file_check_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Images, ground truth and camera_info (three topics) in small chunks.
  std::string valid_bag(const std::string& name, const std::string& compression) const {
    SyntheticBag spec;
    spec.path = path(name);
    spec.compression = compression;
    spec.gt_type = "pose";
    spec.camera_info = true;
    spec.frames = 12;
    spec.chunk_bytes = 2048;
    write_bag(spec);
    return spec.path;
  }
  fs::path dir_;
};

// The check's error on the file, "" when it passes.
std::string damage(const std::string& file) {
  try {
    check_bag_file(file);
  } catch (const BagDamaged& e) {
    return e.what();
  }
  return "";
}

// The check's damaged chunk, "" without one.
std::string chunk_damage(const std::string& file) {
  const auto state = check_bag_file(file);
  return state.damaged_chunk ? state.damaged_chunk->reason : "";
}

// The middle one of the file's chunks: the frames before it can be read.
Rec middle_chunk(const std::vector<Rec>& recs) {
  std::vector<const Rec*> chunks;
  for (const Rec& r : recs)
    if (r.op == kChunk) chunks.push_back(&r);
  return *chunks.at(chunks.size() / 2);
}

// The source's frames up to its end, and the error it ended with ("" for none).
std::size_t replay(const std::string& file, std::string* error) {
  PluginHarness h("plugin: bag\npath: " + file + "\nimage_topic: /cam/image_raw\n", PluginKind::kSource);
  auto& source = dynamic_cast<Source&>(h.stage());
  std::size_t frames = 0;
  try {
    while (source.next()) ++frames;
  } catch (const StageError& e) {
    *error = e.what();
  }
  return frames;
}

std::string config_error(const std::string& file, const std::string& extra = "") {
  try {
    PluginHarness h("plugin: bag\npath: " + file + "\nimage_topic: /cam/image_raw\n" + extra, PluginKind::kSource);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_F(BagFileCheckTest, ValidBagsPassInEveryCompression) {
  for (const std::string c : {"none", "lz4", "bz2"}) {
    const std::string file = valid_bag(c + ".bag", c);
    const auto recs = records(read_bytes(file));
    EXPECT_GT(std::count_if(recs.begin(), recs.end(), [](const Rec& r) { return r.op == kChunk; }), 3) << c;
    EXPECT_EQ(damage(file), "") << c;
    EXPECT_FALSE(check_bag_file(file).truncated) << c;
    // The plugin opens it past the check.
    EXPECT_EQ(PluginHarness("plugin: bag\npath: " + file + "\nimage_topic: /cam/image_raw\ngt_topic: /vicon/drone\n"
                            "camera_info_topic: /cam/camera_info\n",
                            PluginKind::kSource)
                  .pull()
                  .size(),
              12u)
        << c;
  }
  // One large chunk (one message per chunk is the other extreme, chunk_bytes 1).
  SyntheticBag spec;
  spec.path = path("one_chunk.bag");
  spec.chunk_bytes = 1 << 20;
  write_bag(spec);
  EXPECT_EQ(damage(spec.path), "");
  spec.path = path("tiny_chunks.bag");
  spec.chunk_bytes = 1;
  spec.compression = "bz2";
  write_bag(spec);
  EXPECT_EQ(damage(spec.path), "");
}

TEST_F(BagFileCheckTest, AnEmptyBagPasses) {
  const std::string file = path("empty.bag");
  { rosbag::Bag bag(file, rosbag::bagmode::Write); }
  const auto state = check_bag_file(file);
  EXPECT_FALSE(state.truncated) << state.reason;
  EXPECT_EQ(damage(file), "");
}

// The fuzzer's finding: ros::Header::parse read a connection header's field past its end.
TEST_F(BagFileCheckTest, AConnectionHeaderFieldPastItsHeaderIsNamed) {
  const std::string file = valid_bag("v.bag", "none");
  std::string b = read_bytes(file);
  const Rec conn = first(records(b), kConnection);  // the index's first connection record
  // Its data is the connection header; its first field's length is made to run past it.
  put(b, conn.data_pos, conn.data_len, 4);
  const std::string bad = path("bad.bag");
  write_bytes(bad, b);
  const std::string want = "bag " + bad + ": record at byte " + std::to_string(conn.pos) +
                           " (connection): connection header field of " + std::to_string(conn.data_len) +
                           " bytes runs past the connection header's end (" + std::to_string(conn.data_len) +
                           " bytes)";
  EXPECT_EQ(damage(bad), want);
  try {
    check_bag_file(bad);
  } catch (const BagDamaged& e) {
    EXPECT_EQ(e.offset(), conn.pos);
  }
  const std::string e = config_error(bad);
  EXPECT_NE(e.find(want), std::string::npos) << e;
}

TEST_F(BagFileCheckTest, ARecordFieldPastItsHeaderIsNamed) {
  const std::string file = valid_bag("v.bag", "lz4");
  std::string b = read_bytes(file);
  const Rec chunk = first(records(b), kChunk);
  // The chunk header's first field: 300 bytes in a header of fewer.
  put(b, chunk.pos + 4, 300, 4);
  const std::string bad = path("bad.bag");
  write_bytes(bad, b);
  const std::string want = "bag " + bad + ": record at byte " + std::to_string(chunk.pos) +
                           " (record): header field of 300 bytes runs past the header's end (" +
                           std::to_string(chunk.header_len) + " bytes)";
  EXPECT_EQ(damage(bad), want);
  const std::string e = config_error(bad);
  EXPECT_NE(e.find(want), std::string::npos) << e;
}

TEST_F(BagFileCheckTest, AHeaderLengthPastTheFileEndIsNamed) {
  const std::string file = valid_bag("v.bag", "lz4");
  std::string b = read_bytes(file);
  const Rec chunk = first(records(b), kChunk);
  put(b, chunk.pos, 0x10000000, 4);
  const std::string bad = path("bad.bag");
  write_bytes(bad, b);
  const std::string want = "bag " + bad + ": record at byte " + std::to_string(chunk.pos) +
                           " (record): header of 268435456 bytes runs past the end of the file (" +
                           std::to_string(b.size()) + " bytes)";
  EXPECT_EQ(damage(bad), want);
  const std::string e = config_error(bad);
  EXPECT_NE(e.find(want), std::string::npos) << e;
  // Not taken for a truncated bag: the index is there, so nothing is reindexed.
  EXPECT_EQ(e.find("reindex"), std::string::npos) << e;
}

TEST_F(BagFileCheckTest, ADataLengthPastTheFileEndIsNamed) {
  const std::string file = valid_bag("v.bag", "none");
  std::string b = read_bytes(file);
  const Rec chunk = first(records(b), kChunk);
  put(b, chunk.data_len_at(), b.size(), 4);
  const std::string bad = path("bad.bag");
  write_bytes(bad, b);
  const std::string want = "bag " + bad + ": record at byte " + std::to_string(chunk.pos) + " (chunk): data of " +
                           std::to_string(b.size()) + " bytes runs past the end of the file (" +
                           std::to_string(b.size()) + " bytes)";
  EXPECT_EQ(damage(bad), want);
  const std::string e = config_error(bad);
  EXPECT_NE(e.find(want), std::string::npos) << e;
}

TEST_F(BagFileCheckTest, AMessageDataLengthPastItsChunkIsNamed) {
  // rosbag copies a message's data by its declared size out of the chunk's buffer.
  const std::string file = valid_bag("v.bag", "none");
  std::string b = read_bytes(file);
  const Rec chunk = middle_chunk(records(b));
  Rec inner = record_at(b, chunk.data_pos);
  while (inner.op != kMessageData) inner = record_at(b, inner.end());
  put(b, inner.data_len_at(), chunk.end() - inner.data_pos + 1, 4);
  const std::string bad = path("bad.bag");
  write_bytes(bad, b);
  // Damage inside a chunk leaves the bag readable up to the chunk.
  EXPECT_EQ(damage(bad), "");
  const std::string want = "bag " + bad + ": record at byte " + std::to_string(inner.pos) + " (message data): data of " +
                           std::to_string(chunk.end() - inner.data_pos + 1) +
                           " bytes runs past the end of the chunk's data (" + std::to_string(chunk.data_len) + " bytes)";
  EXPECT_EQ(chunk_damage(bad), want);
  std::string error;
  const std::size_t frames = replay(bad, &error);
  EXPECT_GT(frames, 0u);
  EXPECT_LT(frames, 12u);
  EXPECT_NE(error.find("the bag ends early, at a damaged chunk (" + want + "); " + std::to_string(frames) +
                       " frames before it were delivered"),
            std::string::npos)
      << error;
}

TEST_F(BagFileCheckTest, AnIndexPosPastTheEndIsDamageWhenTheIndexIsThere) {
  const std::string file = valid_bag("v.bag", "lz4");
  std::string b = read_bytes(file);
  const auto recs = records(b);
  const Rec header = first(recs, kBagHeader);
  const std::uint64_t index_pos = get(b, header.value_at.at("index_pos"), 8);
  put(b, header.value_at.at("index_pos"), b.size() + 1000, 8);
  const std::string bad = path("bad.bag");
  write_bytes(bad, b);
  const std::string want = "bag " + bad + ": record at byte 13 (bag header): its index_pos " +
                           std::to_string(b.size() + 1000) + " is past the end of the file (" +
                           std::to_string(b.size()) + " bytes), but the file holds its index (a connection record at byte " +
                           std::to_string(index_pos) + ")";
  EXPECT_EQ(damage(bad), want);
  const std::string e = config_error(bad);
  EXPECT_NE(e.find(want), std::string::npos) << e;
}

TEST_F(BagFileCheckTest, AChunkInfoPointingIntoAChunkIsNamed) {
  const std::string file = valid_bag("v.bag", "bz2");
  std::string b = read_bytes(file);
  const auto recs = records(b);
  const Rec info = first(recs, kChunkInfo);
  const std::uint64_t chunk_pos = get(b, info.value_at.at("chunk_pos"), 8);
  put(b, info.value_at.at("chunk_pos"), chunk_pos + 20, 8);
  const std::string bad = path("bad.bag");
  write_bytes(bad, b);
  const std::string want = "bag " + bad + ": record at byte " + std::to_string(info.pos) +
                           " (chunk info): its chunk_pos " + std::to_string(chunk_pos + 20) + " is no chunk record's start";
  EXPECT_EQ(damage(bad), want);
  const std::string e = config_error(bad);
  EXPECT_NE(e.find(want), std::string::npos) << e;
}

TEST_F(BagFileCheckTest, AnIndexEntryPointingBetweenMessagesIsNamed) {
  const std::string file = valid_bag("v.bag", "lz4");
  std::string b = read_bytes(file);
  const auto recs = records(b);
  const Rec chunk = middle_chunk(recs);
  const Rec index = record_at(b, chunk.end());  // its first index record
  const std::uint64_t offset = get(b, index.data_pos + 8, 4);
  put(b, index.data_pos + 8, offset + 3, 4);
  const std::string bad = path("bad.bag");
  write_bytes(bad, b);
  EXPECT_EQ(chunk_damage(bad), "bag " + bad + ": record at byte " + std::to_string(index.pos) +
                                   " (index data): entry 0 points at byte " + std::to_string(offset + 3) +
                                   " of the chunk at byte " + std::to_string(chunk.pos) + ", where no message record starts");
  std::string error;
  EXPECT_GT(replay(bad, &error), 0u);
  EXPECT_NE(error.find("damaged chunk"), std::string::npos) << error;
}

TEST_F(BagFileCheckTest, DamagedLz4AndBz2ChunksAreNamed) {
  for (const std::string c : {"lz4", "bz2"}) {
    const std::string file = valid_bag(c + ".bag", c);
    std::string b = read_bytes(file);
    const auto recs = records(b);
    const Rec chunk = middle_chunk(recs);
    for (std::uint64_t k = 0; k < 16; ++k) b.at(chunk.data_pos + chunk.data_len / 2 + k) ^= 0x5a;
    const std::string bad = path("bad_" + c + ".bag");
    write_bytes(bad, b);
    const std::string want = "bag " + bad + ": record at byte " + std::to_string(chunk.pos) + " (chunk): its " + c +
                             " data is damaged (" +
                             (c == "lz4" ? "ERROR_contentChecksum_invalid" : "libbz2 error -4") + ")";
    EXPECT_EQ(damage(bad), "") << c;
    EXPECT_EQ(chunk_damage(bad), want) << c;
    // rosbag never decompresses it: the frames before it, then the error naming it.
    std::string error;
    const std::size_t frames = replay(bad, &error);
    EXPECT_GT(frames, 0u) << c;
    EXPECT_LT(frames, 12u) << c;
    EXPECT_NE(error.find("at a damaged chunk (" + want + ")"), std::string::npos) << error;
    // The first chunk damaged: no image before it.
    b = read_bytes(file);
    const Rec head = first(recs, kChunk);
    for (std::uint64_t k = 0; k < 16; ++k) b.at(head.data_pos + head.data_len / 2 + k) ^= 0x5a;
    write_bytes(bad, b);
    const std::string e = config_error(bad);
    EXPECT_NE(e.find("(bag '" + bad + "', topic '/cam/image_raw' has no message before it)"), std::string::npos) << e;
  }
}

// The chunk header's size field bounds the decompressed data (rosbag decompresses into a buffer
// of that size).
TEST_F(BagFileCheckTest, AChunkSizeFieldThatDisagreesWithItsDataIsNamed) {
  for (const std::string c : {"lz4", "bz2"}) {
    const std::string file = valid_bag(c + ".bag", c);
    std::string b = read_bytes(file);
    const Rec chunk = middle_chunk(records(b));
    const std::uint64_t size = get(b, chunk.value_at.at("size"), 4);
    const std::string bad = path("bad_" + c + ".bag");
    put(b, chunk.value_at.at("size"), size - 1, 4);
    write_bytes(bad, b);
    EXPECT_EQ(chunk_damage(bad), "bag " + bad + ": record at byte " + std::to_string(chunk.pos) + " (chunk): its " + c +
                                     " data decompresses to more than its 'size' field's " + std::to_string(size - 1) +
                                     " bytes")
        << c;
    put(b, chunk.value_at.at("size"), size + 1, 4);
    write_bytes(bad, b);
    EXPECT_EQ(chunk_damage(bad), "bag " + bad + ": record at byte " + std::to_string(chunk.pos) + " (chunk): its " + c +
                                     " data decompresses to " + std::to_string(size) + " bytes, its 'size' field says " +
                                     std::to_string(size + 1))
        << c;
    std::string error;
    EXPECT_GT(replay(bad, &error), 0u) << c;
    EXPECT_NE(error.find("at a damaged chunk (bag " + bad + ": record at byte " + std::to_string(chunk.pos) + " (chunk)"),
              std::string::npos)
        << error;
  }
}

TEST_F(BagFileCheckTest, ATruncatedBagIsTruncationNotDamageAndIsStillRecovered) {
  const std::string file = valid_bag("v.bag", "lz4");
  const std::string b = read_bytes(file);
  const std::string cut = path("cut.bag");
  write_bytes(cut, b.substr(0, b.size() / 2));
  const std::vector<Rec> recs = records(b);
  const Rec* inside = nullptr;  // the record the cut falls in
  for (const Rec& r : recs)
    if (r.pos < b.size() / 2 && r.end() > b.size() / 2) inside = &r;
  ASSERT_NE(inside, nullptr);
  const auto state = check_bag_file(cut);
  EXPECT_TRUE(state.truncated);
  EXPECT_EQ(state.reason, "bag " + cut + ": its index_pos " + std::to_string(get(b, first(recs, kBagHeader).value_at.at("index_pos"), 8)) +
                              " is past the end of the file (" + std::to_string(b.size() / 2) +
                              " bytes) and the file ends inside the record at byte " + std::to_string(inside->pos) +
                              ": a copy cut short");
  // Without recovery: the reason; with it, the frames before the cut (test_bag_source has the rest).
  const std::string e = config_error(cut, "recover_truncated: false\n");
  EXPECT_NE(e.find("cannot be read: " + state.reason), std::string::npos) << e;
  PluginHarness h("plugin: bag\npath: " + cut + "\nimage_topic: /cam/image_raw\n", PluginKind::kSource);
  auto& source = dynamic_cast<Source&>(h.stage());
  std::size_t frames = 0;
  try {
    while (source.next()) ++frames;
  } catch (const StageError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_GT(frames, 2u);
  EXPECT_LT(frames, 12u);

  // A killed recording: rosbag writes index_pos when the bag is closed.
  std::string killed = b;
  put(killed, first(recs, kBagHeader).value_at.at("index_pos"), 0, 8);
  write_bytes(path("killed.bag"), killed);
  const auto k = check_bag_file(path("killed.bag"));
  EXPECT_TRUE(k.truncated);
  EXPECT_EQ(k.reason, "bag " + path("killed.bag") + ": its index_pos is 0: the bag was never closed (a killed recording?)");
  EXPECT_EQ(config_error(path("killed.bag")), "");
}

// fuzz_bag's findings (tests/fuzz/corpus/bag/, first byte: the fuzzer's option byte, the rest the
// bag): a connection header whose first field claims 300,000 bytes of a 1,469-byte header
// (ros::Header::parse read past the heap block: ASan heap-buffer-overflow), and two bags whose
// header lengths made rosbag allocate up to gigabytes (libFuzzer: out-of-memory).
TEST_F(BagFileCheckTest, TheFuzzerFindingsAreConfigurationErrors) {
  const std::string corpus = std::string(YOLOTAG_SOURCE_DIR) + "/tests/fuzz/corpus/bag/";
  const std::pair<std::string, std::string> findings[] = {
      {"connection_header_overflow",
       ": record at byte 15822 (connection): connection header field of 300000 bytes runs past the connection "
       "header's end (1469 bytes)"},
      {"header_length_oom_1",
       ": record at byte 4117 (record): header of 538976288 bytes runs past the end of the file (22890 bytes)"},
      {"header_length_oom_2",
       ": record at byte 4117 (record): header of 6553600 bytes runs past the end of the file (14115 bytes)"},
  };
  for (const auto& [name, want] : findings) {
    const std::string input = read_bytes(corpus + name);
    ASSERT_GT(input.size(), 1u) << name;
    const std::string file = path(name + ".bag");
    write_bytes(file, input.substr(1));
    EXPECT_EQ(damage(file), "bag " + file + want) << name;
    const std::string e = config_error(file, "recover_truncated: false\n");
    EXPECT_NE(e.find("bag " + file + want), std::string::npos) << e;
  }
}

// The check's cost (docs: plugins/sources/bag/README.md), not run by default:
//   test_bag_file_check --gtest_also_run_disabled_tests --gtest_filter='*Cost*'
// 640x480 bgr8 images in rosbag's default 768 KiB chunks; best of 3 from the page cache; with
// rosbag's own open and a read of every message for scale.
TEST_F(BagFileCheckTest, DISABLED_CostPerMegabyte) {
  for (const std::string c : {"none", "lz4", "bz2"}) {
    SyntheticBag spec;
    spec.path = path("large_" + c + ".bag");
    spec.compression = c;
    spec.frames = 60;
    spec.width = 640;
    spec.height = 480;
    spec.gt_type = "pose";
    spec.chunk_bytes = 768 * 1024;
    write_bag(spec);
    const double mb = static_cast<double>(fs::file_size(spec.path)) / 1e6;
    auto best_ms = [](const auto& f) {
      double best = 1e30;
      for (int k = 0; k < 3; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      return best;
    };
    const double check = best_ms([&] { EXPECT_EQ(damage(spec.path), ""); });
    const double open = best_ms([&] { rosbag::Bag bag(spec.path, rosbag::bagmode::Read); });
    const double read = best_ms([&] {
      rosbag::Bag bag(spec.path, rosbag::bagmode::Read);
      rosbag::View view(bag);
      std::size_t bytes = 0;
      for (const rosbag::MessageInstance& m : view) bytes += m.size();
      EXPECT_GT(bytes, 0u);
    });
    const std::string small = valid_bag("small_" + c + ".bag", c);  // as the other tests' bags
    const double small_mb = static_cast<double>(fs::file_size(small)) / 1e6;
    const double small_check = best_ms([&] { EXPECT_EQ(damage(small), ""); });
    std::printf("%-4s %7.3f MB: check %8.3f ms\n", c.c_str(), small_mb, small_check);
    std::printf("%-4s %7.1f MB: check %8.1f ms (%6.2f ms/MB); rosbag open %7.1f ms, open + read all %8.1f ms\n",
                c.c_str(), mb, check, check / mb, open, read);
  }
}
