#pragma once
// A structural check of a ROS bag (format 2.0) before librosbag opens it. Debian's librosbag
// trusts the file's lengths: ros::Header::parse reads each header field's declared length
// without checking that it fits in its header, and a message's data is copied out of its chunk
// by its declared size, so a damaged bag made rosbag::Bag's constructor read past a heap block
// (fuzz_bag). This walks every record of the file (http://wiki.ros.org/Bags/Format/2.0): each
// length against its container, each record's required fields and their sizes, the index that
// rosbag reads at open (connection and chunk-info records at index_pos, the index-data records
// after each chunk) and every chunk's records (lz4 and bz2 chunks decompressed, bounded by the
// chunk's size field), and that every index entry points at a message record of its chunk.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace yolotag::bag {

// A bag rosbag must not read. what(): "bag PATH: record at byte N (KIND): what is wrong".
class BagDamaged : public std::runtime_error {
 public:
  BagDamaged(const std::string& message, std::uint64_t offset)
      : std::runtime_error(message), offset_(offset) {}
  std::uint64_t offset() const { return offset_; }  // where in the file it is wrong

 private:
  std::uint64_t offset_;
};

// A chunk whose contents are damaged (its compressed data, its records, its index entries) in a
// bag whose structure and index are whole. rosbag reads a chunk only when a message in it is
// read, so the messages before `t` can still be read safely; none at or after it.
struct DamagedChunk {
  std::uint64_t offset = 0;         // of the chunk record
  std::uint32_t sec = 0, nsec = 0;  // its earliest message time (its index entries, its chunk info)
  std::string reason;               // "bag PATH: record at byte N (chunk): ..."
};

// What a bag that can be read (at least in part) is. truncated: the records are intact up to
// the file's end (or a cut inside its last record) but the index is missing: a recording that
// was killed (index_pos 0) or a copy cut short (index_pos past the end). rosbag cannot open it,
// but `rosbag reindex` recovers the records before the cut (bag_recovery.hpp).
struct BagFileState {
  bool truncated = false;
  std::string reason;  // truncated: "bag PATH: ..." saying why; empty otherwise
  std::optional<DamagedChunk> damaged_chunk;  // the earliest in time, if any
};

// Walks the whole file. Throws BagDamaged for a bag that rosbag must not open (any damage but a
// truncation or a damaged chunk), std::runtime_error when the file cannot be read at all.
BagFileState check_bag_file(const std::filesystem::path& path);

}  // namespace yolotag::bag
