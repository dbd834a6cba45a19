#include "bag_file_check.hpp"

#include <bzlib.h>
#include <fcntl.h>
#include <lz4frame.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <vector>

namespace yolotag::bag {

namespace fs = std::filesystem;

namespace {

// Record ops of format 2.0 (http://wiki.ros.org/Bags/Format/2.0).
enum Op : int {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};

std::string op_name(int op) {
  switch (op) {
    case kMessageData: return "message data";
    case kBagHeader: return "bag header";
    case kIndexData: return "index data";
    case kChunk: return "chunk";
    case kChunkInfo: return "chunk info";
    case kConnection: return "connection";
    default: {
      char hex[8];
      std::snprintf(hex, sizeof hex, "op 0x%02x", op);
      return hex;
    }
  }
}

std::string n(std::uint64_t v) { return std::to_string(v); }

std::uint64_t little_endian(const std::uint8_t* p, std::size_t size) {
  std::uint64_t v = 0;
  for (std::size_t i = size; i-- > 0;) v = (v << 8) | p[i];
  return v;
}

// A check that failed. `cut`: the record runs past the end of the file (a truncated bag, when
// the index is missing too), rather than past a length inside the file.
class Finding : public std::runtime_error {
 public:
  Finding(const std::string& message, std::uint64_t offset, bool cut)
      : std::runtime_error(message), offset(offset), cut(cut) {}
  std::uint64_t offset;
  bool cut;
};

// What records are read from: the file, or a chunk's decompressed data in memory.
class Bytes {
 public:
  virtual ~Bytes() = default;
  virtual void read(std::uint64_t pos, void* out, std::size_t size) const = 0;
};

class FileBytes : public Bytes {
 public:
  explicit FileBytes(const fs::path& path) : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
    struct stat st {};
    if (fd_ < 0 || ::fstat(fd_, &st) != 0) {
      const std::string reason = std::strerror(errno);
      if (fd_ >= 0) ::close(fd_);
      throw std::runtime_error("bag " + path.string() + ": cannot open it: " + reason);
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
    path_ = path.string();
  }
  ~FileBytes() override { ::close(fd_); }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  std::uint64_t size() const { return size_; }

  // Callers check the range against size() first: a short read here is an I/O error.
  void read(std::uint64_t pos, void* out, std::size_t size) const override {
    auto* p = static_cast<char*>(out);
    while (size > 0) {
      const ssize_t got = ::pread(fd_, p, size, static_cast<off_t>(pos));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        throw std::runtime_error("bag " + path_ + ": cannot read byte " + n(pos) + ": " +
                                 (got < 0 ? std::strerror(errno) : "the file shrank while it was read"));
      }
      p += got;
      pos += static_cast<std::uint64_t>(got);
      size -= static_cast<std::size_t>(got);
    }
  }

 private:
  int fd_;
  std::uint64_t size_ = 0;
  std::string path_;
};

class MemoryBytes : public Bytes {
 public:
  explicit MemoryBytes(const std::vector<std::uint8_t>& data) : data_(data) {}
  void read(std::uint64_t pos, void* out, std::size_t size) const override {
    std::memcpy(out, data_.data() + pos, size);
  }

 private:
  const std::vector<std::uint8_t>& data_;
};

// A container of records: the file, or one chunk's data.
struct Region {
  const Bytes* bytes = nullptr;
  std::uint64_t begin = 0, end = 0;  // in `bytes`
  std::string name;                  // "the file", "the chunk's data"
  std::string where;                 // "" in the file; "chunk at byte C (lz4): " in a chunk's memory
  std::string unit;                  // "" in the file; " of its decompressed data" in memory
  bool in_memory = false;
  std::uint64_t chunk_pos = 0;       // in_memory: the chunk record's offset in the file
  bool top_level = false;            // its end is the file's end
};

struct Record {
  std::uint64_t pos = 0;  // its header_len, in its region's bytes
  int op = 0;
  std::map<std::string, std::string> fields;
  std::uint64_t data_pos = 0;
  std::uint32_t data_len = 0;
  std::uint64_t end() const { return data_pos + data_len; }
};

struct IndexRef {  // an index-data record after a chunk
  std::uint64_t pos = 0, data_pos = 0;
  std::uint32_t conn = 0, count = 0;
};

// A message time as one number that sorts as the time does: sec in the high half.
using TimeKey = std::uint64_t;
constexpr TimeKey kNoTime = ~TimeKey{0};

struct Chunk {
  std::uint64_t pos = 0, data_pos = 0;
  std::uint32_t data_len = 0, size = 0;
  std::string compression;
  std::vector<IndexRef> index;
  bool indexed = false;         // a chunk-info record points at it: rosbag reads it
  TimeKey start = kNoTime;      // its chunk info's start_time
};

class Walker {
 public:
  explicit Walker(const fs::path& path) : prefix_("bag " + path.string() + ": "), file_(path) {}
  BagFileState run();

 private:
  [[noreturn]] void fail(const Region& r, std::uint64_t pos, const std::string& kind,
                         const std::string& reason, bool cut = false) const {
    throw Finding(prefix_ + r.where + "record at byte " + n(pos) + r.unit + " (" + kind + "): " + reason,
                  r.in_memory ? r.chunk_pos : pos, cut && r.top_level);
  }
  BagFileState truncated(const std::string& reason) const { return {true, prefix_ + reason, std::nullopt}; }

  Record read_record(const Region& r, std::uint64_t pos, const std::string& expected) const;
  std::map<std::string, std::string> parse_header(const std::vector<std::uint8_t>& h, const Region& r,
                                                  std::uint64_t pos, const std::string& kind,
                                                  const std::string& what) const;
  std::uint64_t uint_field(const Region& r, const Record& rec, const std::string& name, std::size_t size) const;
  const std::string& string_field(const Region& r, const Record& rec, const std::string& name,
                                  std::size_t min_size) const;
  std::vector<std::uint8_t> data_of(const Region& r, const Record& rec) const;
  std::uint32_t check_connection(const Region& r, const Record& rec) const;
  void check_chunk(const Chunk& c) const;
  TimeKey earliest_entry(const Chunk& c) const;
  std::vector<std::uint8_t> decompress(const Region& file, const Chunk& c) const;

  std::string prefix_;  // "bag PATH: "
  FileBytes file_;
  std::set<std::uint32_t> connections_;     // ids of the index's connection records
  std::map<std::uint64_t, Chunk> chunks_;   // by their offset
  struct FreeLz4 {
    void operator()(LZ4F_dctx* c) const { LZ4F_freeDecompressionContext(c); }
  };
  mutable std::unique_ptr<LZ4F_dctx, FreeLz4> lz4_;  // decompress()'s, kept from chunk to chunk
};

std::map<std::string, std::string> Walker::parse_header(const std::vector<std::uint8_t>& h, const Region& r,
                                                        std::uint64_t pos, const std::string& kind,
                                                        const std::string& what) const {
  // ros::Header::parse reads each field's length and then that many bytes, whatever is left of
  // the header: every length must be checked here.
  std::map<std::string, std::string> fields;
  std::size_t at = 0;
  while (at < h.size()) {
    if (h.size() - at < 4) {
      fail(r, pos, kind, what + " ends " + n(h.size() - at) + " bytes into a field's length (" + what + " of " +
                             n(h.size()) + " bytes)");
    }
    const std::uint64_t len = little_endian(h.data() + at, 4);
    at += 4;
    if (len > h.size() - at) {
      fail(r, pos, kind, what + " field of " + n(len) + " bytes runs past the " + what + "'s end (" + n(h.size()) +
                             " bytes)");
    }
    const std::string field(reinterpret_cast<const char*>(h.data() + at), static_cast<std::size_t>(len));
    at += static_cast<std::size_t>(len);
    const auto eq = field.find('=');
    if (eq == std::string::npos) {
      fail(r, pos, kind, what + " field '" + field.substr(0, 32) + "' has no '='");
    }
    fields[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return fields;
}

Record Walker::read_record(const Region& r, std::uint64_t pos, const std::string& expected) const {
  Record rec;
  rec.pos = pos;
  const std::string size_of = r.name + " (" + n(r.end - r.begin) + " bytes)";
  if (r.end - pos < 4) fail(r, pos, expected, "its header length runs past the end of " + size_of, true);
  std::uint8_t word[4];
  r.bytes->read(pos, word, 4);
  const std::uint64_t header_len = little_endian(word, 4);
  if (header_len > r.end - pos - 4) {
    fail(r, pos, expected, "header of " + n(header_len) + " bytes runs past the end of " + size_of, true);
  }
  std::vector<std::uint8_t> header(static_cast<std::size_t>(header_len));
  r.bytes->read(pos + 4, header.data(), header.size());
  rec.fields = parse_header(header, r, pos, expected, "header");
  const auto op = rec.fields.find("op");
  if (op == rec.fields.end()) fail(r, pos, expected, "its header has no 'op' field");
  if (op->second.size() != 1) {
    fail(r, pos, expected, "its 'op' field is " + n(op->second.size()) + " bytes, not 1");
  }
  rec.op = static_cast<std::uint8_t>(op->second[0]);
  const std::string kind = op_name(rec.op);
  const std::uint64_t len_pos = pos + 4 + header_len;
  if (r.end - len_pos < 4) fail(r, pos, kind, "its data length runs past the end of " + size_of, true);
  r.bytes->read(len_pos, word, 4);
  rec.data_len = static_cast<std::uint32_t>(little_endian(word, 4));
  rec.data_pos = len_pos + 4;
  if (rec.data_len > r.end - rec.data_pos) {
    fail(r, pos, kind, "data of " + n(rec.data_len) + " bytes runs past the end of " + size_of, true);
  }
  return rec;
}

std::uint64_t Walker::uint_field(const Region& r, const Record& rec, const std::string& name, std::size_t size) const {
  // rosbag reads these by memcpy of sizeof(T) after checking the size: a missing or wrong-sized
  // field is an exception there, not memory damage, but it is just as unreadable.
  const auto f = rec.fields.find(name);
  if (f == rec.fields.end()) fail(r, rec.pos, op_name(rec.op), "its header has no '" + name + "' field");
  if (f->second.size() != size) {
    fail(r, rec.pos, op_name(rec.op),
         "its '" + name + "' field is " + n(f->second.size()) + " bytes, not " + n(size));
  }
  return little_endian(reinterpret_cast<const std::uint8_t*>(f->second.data()), size);
}

const std::string& Walker::string_field(const Region& r, const Record& rec, const std::string& name,
                                        std::size_t min_size) const {
  const auto f = rec.fields.find(name);
  if (f == rec.fields.end()) fail(r, rec.pos, op_name(rec.op), "its header has no '" + name + "' field");
  if (f->second.size() < min_size) fail(r, rec.pos, op_name(rec.op), "its '" + name + "' field is empty");
  return f->second;
}

std::vector<std::uint8_t> Walker::data_of(const Region& r, const Record& rec) const {
  std::vector<std::uint8_t> data(rec.data_len);
  r.bytes->read(rec.data_pos, data.data(), data.size());
  return data;
}

std::uint32_t Walker::check_connection(const Region& r, const Record& rec) const {
  const auto id = static_cast<std::uint32_t>(uint_field(r, rec, "conn", 4));
  string_field(r, rec, "topic", 1);
  // Its data is a header too (the publisher's connection header), which rosbag parses as one.
  Record inner;
  inner.pos = rec.pos;
  inner.op = rec.op;
  inner.fields = parse_header(data_of(r, rec), r, rec.pos, "connection", "connection header");
  for (const char* name : {"type", "md5sum", "message_definition"}) {
    if (inner.fields.count(name) == 0) fail(r, rec.pos, "connection", std::string("its connection header has no '") + name + "' field");
  }
  if (inner.fields["type"].empty()) fail(r, rec.pos, "connection", "its connection header's 'type' field is empty");
  if (inner.fields["md5sum"].size() != 32 && inner.fields["md5sum"] != "*") {
    fail(r, rec.pos, "connection",
         "its connection header's 'md5sum' field is " + n(inner.fields["md5sum"].size()) + " bytes, not 32");
  }
  return id;
}

std::vector<std::uint8_t> Walker::decompress(const Region& file, const Chunk& c) const {
  std::vector<std::uint8_t> in(c.data_len);
  file_.read(c.data_pos, in.data(), in.size());
  // The size field bounds the output (rosbag allocates that much and decompresses into it). The
  // output grows as it comes (doubling, up to the size field), so a damaged size field does not
  // allocate by itself; a byte past it goes to `spill` and is an error.
  std::vector<std::uint8_t> out(std::min<std::size_t>(c.size, std::size_t{1} << 20));
  std::size_t have = 0;
  std::uint8_t spill[1];
  const std::string kind = "chunk";
  // Where the decoder writes next, and how much room it has there.
  auto room = [&](std::uint8_t** dst, std::size_t* cap) {
    if (have == out.size() && out.size() < c.size) out.resize(std::min<std::size_t>(c.size, 2 * out.size()));
    if (have < out.size()) {
      *dst = out.data() + have;
      *cap = out.size() - have;
    } else {
      *dst = spill;
      *cap = sizeof spill;
    }
  };
  auto produced = [&](const std::uint8_t* dst, std::size_t count) {
    if (dst == spill && count > 0) {
      fail(file, c.pos, kind, "its " + c.compression + " data decompresses to more than its 'size' field's " +
                                  n(c.size) + " bytes");
    }
    have += count;
  };
  std::size_t left = in.size();
  if (c.compression == "lz4") {
    // roslz4 writes the LZ4 frame format, which liblz4's frame decoder reads.
    // One context for all chunks: a new one allocates its block buffers (1 MiB blocks in
    // roslz4's frames) for every chunk, which cost more than the decompression itself.
    if (!lz4_) {
      LZ4F_dctx* raw = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) throw std::bad_alloc();
      lz4_.reset(raw);
    }
    LZ4F_resetDecompressionContext(lz4_.get());  // a damaged chunk before may have left it mid-frame
    const std::uint8_t* src = in.data();
    std::size_t more = 1;
    while (true) {
      std::uint8_t* dst = nullptr;
      std::size_t dst_size = 0, src_size = left;
      room(&dst, &dst_size);
      more = LZ4F_decompress(lz4_.get(), dst, &dst_size, src, &src_size, nullptr);
      if (LZ4F_isError(more)) {
        fail(file, c.pos, kind, std::string("its lz4 data is damaged (") + LZ4F_getErrorName(more) + ")");
      }
      produced(dst, dst_size);
      src += src_size;
      left -= src_size;
      if (more == 0 || (src_size == 0 && dst_size == 0)) break;
    }
    if (more != 0) fail(file, c.pos, kind, "its lz4 data ends before its lz4 frame does");
  } else {
    bz_stream s{};
    if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) throw std::bad_alloc();
    const std::unique_ptr<bz_stream, int (*)(bz_stream*)> end(&s, BZ2_bzDecompressEnd);
    s.next_in = reinterpret_cast<char*>(in.data());
    s.avail_in = static_cast<unsigned>(in.size());
    while (true) {
      std::uint8_t* dst = nullptr;
      std::size_t cap = 0;
      room(&dst, &cap);
      s.next_out = reinterpret_cast<char*>(dst);
      s.avail_out = static_cast<unsigned>(cap);
      const unsigned in_before = s.avail_in;
      const int rc = BZ2_bzDecompress(&s);
      if (rc != BZ_OK && rc != BZ_STREAM_END) {
        fail(file, c.pos, kind, "its bz2 data is damaged (libbz2 error " + std::to_string(rc) + ")");
      }
      const std::size_t got = cap - s.avail_out;
      produced(dst, got);
      if (rc == BZ_STREAM_END) break;
      if (s.avail_in == in_before && got == 0) fail(file, c.pos, kind, "its bz2 data ends before its bz2 stream does");
    }
    left = s.avail_in;
  }
  if (left != 0) {
    fail(file, c.pos, kind, n(left) + " bytes of its data follow the end of its " + c.compression + " stream");
  }
  if (have != c.size) {
    fail(file, c.pos, kind, "its " + c.compression + " data decompresses to " + n(have) +
                                " bytes, its 'size' field says " + n(c.size));
  }
  return out;
}

void Walker::check_chunk(const Chunk& c) const {
  Region file{&file_, 0, file_.size(), "the file", "", "", false, 0, true};
  std::vector<std::uint8_t> memory;
  MemoryBytes memory_bytes(memory);
  Region r;
  if (c.compression == "none") {
    if (c.size != c.data_len) {
      fail(file, c.pos, "chunk", "its 'size' field says " + n(c.size) + " bytes, its uncompressed data holds " +
                                     n(c.data_len));
    }
    r = Region{&file_, c.data_pos, c.data_pos + c.data_len, "the chunk's data", "", "", false, 0, false};
  } else {
    memory = decompress(file, c);
    r = Region{&memory_bytes, 0, memory.size(), "the chunk's decompressed data",
               "chunk at byte " + n(c.pos) + " (" + c.compression + "): ", " of its decompressed data", true, c.pos,
               false};
  }
  // Its records; an index entry's offset counts from the start of the chunk's (decompressed)
  // data and must be where a message record starts: rosbag parses a header there unchecked.
  std::map<std::uint64_t, std::uint32_t> messages;  // offset in the data -> connection
  for (std::uint64_t pos = r.begin; pos < r.end;) {
    const Record rec = read_record(r, pos, "record");
    if (rec.op == kMessageData) {
      const auto conn = static_cast<std::uint32_t>(uint_field(r, rec, "conn", 4));
      uint_field(r, rec, "time", 8);
      messages[pos - r.begin] = conn;
    } else if (rec.op == kConnection) {
      check_connection(r, rec);
    } else {
      fail(r, pos, op_name(rec.op), "a chunk holds only message data and connection records");
    }
    pos = rec.end();
  }
  for (const IndexRef& ix : c.index) {
    std::vector<std::uint8_t> entries(std::size_t{12} * ix.count);
    file_.read(ix.data_pos, entries.data(), entries.size());
    for (std::uint32_t k = 0; k < ix.count; ++k) {
      const std::uint64_t offset = little_endian(entries.data() + 12 * k + 8, 4);
      const auto m = messages.find(offset);
      if (m == messages.end()) {
        fail(file, ix.pos, "index data", "entry " + n(k) + " points at byte " + n(offset) + " of the chunk at byte " +
                                             n(c.pos) + ", where no message record starts");
      }
      if (m->second != ix.conn) {
        fail(file, ix.pos, "index data", "entry " + n(k) + " points at a message of connection " + n(m->second) +
                                             ", not " + n(ix.conn));
      }
    }
  }
}

TimeKey Walker::earliest_entry(const Chunk& c) const {
  // Index entries hold (sec, nsec, offset); rosbag drops those with time 0.
  TimeKey t = kNoTime;
  for (const IndexRef& ix : c.index) {
    std::vector<std::uint8_t> entries(std::size_t{12} * ix.count);
    file_.read(ix.data_pos, entries.data(), entries.size());
    for (std::uint32_t k = 0; k < ix.count; ++k) {
      const TimeKey e = little_endian(entries.data() + 12 * k, 4) << 32 | little_endian(entries.data() + 12 * k + 4, 4);
      if (e != 0) t = std::min(t, e);
    }
  }
  return t;
}

BagFileState Walker::run() {
  const std::uint64_t size = file_.size();
  const Region file{&file_, 0, size, "the file", "", "", false, 0, true};
  constexpr char kMagic[] = "#ROSBAG V2.0\n";
  constexpr std::uint64_t kMagicSize = sizeof kMagic - 1;
  char magic[kMagicSize] = {};
  if (size >= kMagicSize) file_.read(0, magic, kMagicSize);
  if (size < kMagicSize || std::memcmp(magic, kMagic, kMagicSize) != 0) {
    throw Finding(prefix_ + "it is not a ROS bag (it does not start with '#ROSBAG V2.0')", 0, false);
  }
  const Record header = read_record(file, kMagicSize, "bag header");
  if (header.op != kBagHeader) fail(file, header.pos, "bag header", "it is a " + op_name(header.op) + " record");
  const std::uint64_t index_pos = uint_field(file, header, "index_pos", 8);
  const auto conn_count = static_cast<std::uint32_t>(uint_field(file, header, "conn_count", 4));
  const auto chunk_count = static_cast<std::uint32_t>(uint_field(file, header, "chunk_count", 4));
  const std::uint64_t first = header.end();

  // rosbag writes index_pos when the bag is closed: 0 is a recording that never was.
  if (index_pos == 0) return truncated("its index_pos is 0: the bag was never closed (a killed recording?)");
  if (index_pos > size) {
    // A copy cut short, if the records up to the file's end hold no index; a damaged
    // index_pos if they do.
    std::uint64_t pos = first;
    try {
      while (pos < size) {
        const Record rec = read_record(file, pos, "record");
        if (rec.op == kConnection || rec.op == kChunkInfo) {
          fail(file, header.pos, "bag header",
               "its index_pos " + n(index_pos) + " is past the end of the file (" + n(size) +
                   " bytes), but the file holds its index (a " + op_name(rec.op) + " record at byte " + n(pos) + ")");
        }
        if (rec.op != kChunk && rec.op != kIndexData) {
          fail(file, pos, op_name(rec.op), "only chunk and index data records come before the index");
        }
        pos = rec.end();
      }
    } catch (const Finding& f) {
      if (!f.cut) throw;
      return truncated("its index_pos " + n(index_pos) + " is past the end of the file (" + n(size) +
                       " bytes) and the file ends inside the record at byte " + n(pos) + ": a copy cut short");
    }
    return truncated("its index_pos " + n(index_pos) + " is past the end of the file (" + n(size) +
                     " bytes), which ends after a whole record: a copy cut short");
  }
  if (index_pos < first) {
    fail(file, header.pos, "bag header",
         "its index_pos " + n(index_pos) + " points into the bag header (which ends at byte " + n(first) + ")");
  }

  // The chunks, each followed by its index-data records, up to index_pos.
  Chunk* last = nullptr;
  for (std::uint64_t pos = first; pos < index_pos;) {
    const Record rec = read_record(file, pos, "record");
    if (rec.end() > index_pos) {
      fail(file, pos, op_name(rec.op),
           "it ends at byte " + n(rec.end()) + ", past the start of the index (index_pos " + n(index_pos) + ")");
    }
    if (rec.op == kChunk) {
      Chunk c;
      c.pos = pos;
      c.compression = string_field(file, rec, "compression", 1);
      if (c.compression != "none" && c.compression != "lz4" && c.compression != "bz2") {
        fail(file, pos, "chunk", "its compression '" + c.compression.substr(0, 32) + "' is none of none, lz4, bz2");
      }
      c.size = static_cast<std::uint32_t>(uint_field(file, rec, "size", 4));
      c.data_pos = rec.data_pos;
      c.data_len = rec.data_len;
      last = &(chunks_[pos] = c);
    } else if (rec.op == kIndexData) {
      if (last == nullptr) fail(file, pos, "index data", "it follows no chunk");
      const std::uint64_t ver = uint_field(file, rec, "ver", 4);
      if (ver != 1) fail(file, pos, "index data", "its version is " + n(ver) + ", not 1");
      IndexRef ix;
      ix.pos = pos;
      ix.data_pos = rec.data_pos;
      ix.conn = static_cast<std::uint32_t>(uint_field(file, rec, "conn", 4));
      ix.count = static_cast<std::uint32_t>(uint_field(file, rec, "count", 4));
      if (rec.data_len != std::uint64_t{12} * ix.count) {
        fail(file, pos, "index data", "its data is " + n(rec.data_len) + " bytes, its " + n(ix.count) +
                                          " entries need " + n(std::uint64_t{12} * ix.count));
      }
      last->index.push_back(ix);
    } else if (rec.op == kConnection || rec.op == kChunkInfo) {
      // `rosbag reindex` leaves the index it replaces where it was and appends the new one:
      // records that rosbag never reads from here (only from index_pos), walked for their
      // lengths only.
      last = nullptr;
    } else {
      fail(file, pos, op_name(rec.op), "only chunk and index data records come before the index");
    }
    pos = rec.end();
  }

  // The index, as rosbag reads it at open: conn_count connection records, then chunk_count
  // chunk-info records. A file that ends inside them is a copy cut short.
  std::uint64_t pos = index_pos;
  try {
    for (std::uint32_t i = 0; i < conn_count; ++i) {
      const Record rec = read_record(file, pos, "connection");
      if (rec.op != kConnection) {
        fail(file, pos, op_name(rec.op), "connection record " + n(i + 1) + " of the bag header's " + n(conn_count) +
                                              " belongs here");
      }
      connections_.insert(check_connection(file, rec));
      pos = rec.end();
    }
    for (std::uint32_t i = 0; i < chunk_count; ++i) {
      const Record rec = read_record(file, pos, "chunk info");
      if (rec.op != kChunkInfo) {
        fail(file, pos, op_name(rec.op), "chunk info record " + n(i + 1) + " of the bag header's " + n(chunk_count) +
                                              " belongs here");
      }
      const std::uint64_t ver = uint_field(file, rec, "ver", 4);
      if (ver != 1) fail(file, pos, "chunk info", "its version is " + n(ver) + ", not 1");
      const std::uint64_t chunk_pos = uint_field(file, rec, "chunk_pos", 8);
      const std::uint64_t start_time = uint_field(file, rec, "start_time", 8);  // nsec << 32 | sec
      uint_field(file, rec, "end_time", 8);
      const std::uint64_t count = uint_field(file, rec, "count", 4);
      if (rec.data_len != 8 * count) {
        fail(file, pos, "chunk info", "its data is " + n(rec.data_len) + " bytes, its " + n(count) +
                                          " connections need " + n(8 * count));
      }
      const auto chunk = chunks_.find(chunk_pos);
      if (chunk == chunks_.end()) {
        fail(file, pos, "chunk info", "its chunk_pos " + n(chunk_pos) + " is no chunk record's start");
      }
      // rosbag reads `count` index-data records right after the chunk.
      if (count > chunk->second.index.size()) {
        fail(file, pos, "chunk info", "its count is " + n(count) + ", but the chunk at byte " + n(chunk_pos) +
                                          " is followed by " + n(chunk->second.index.size()) +
                                          " index data records");
      }
      chunk->second.indexed = true;
      chunk->second.start = std::min(chunk->second.start, (start_time << 32) | (start_time >> 32));
      // rosbag reads those index records at open, and looks up the connection of an entry
      // with an invalid time by its id (a null dereference for an id without a record).
      for (std::uint64_t k = 0; k < count; ++k) {
        const IndexRef& ix = chunk->second.index[k];
        if (connections_.count(ix.conn) == 0) {
          fail(file, ix.pos, "index data", "connection " + n(ix.conn) + " is none of the bag's connection records");
        }
      }
      const std::vector<std::uint8_t> pairs = data_of(file, rec);
      for (std::uint64_t k = 0; k < count; ++k) {
        const std::uint64_t conn = little_endian(pairs.data() + 8 * k, 4);
        if (connections_.count(static_cast<std::uint32_t>(conn)) == 0) {
          fail(file, pos, "chunk info", "connection " + n(conn) + " is none of the bag's connection records");
        }
      }
      pos = rec.end();
    }
  } catch (const Finding& f) {
    if (!f.cut) throw;
    return truncated("the file (" + n(size) + " bytes) ends inside its index (the record at byte " + n(pos) +
                     "): a copy cut short");
  }
  // A chunk's contents are read only when one of its messages is: damage there leaves the
  // messages before the chunk readable.
  BagFileState state;
  for (const auto& [chunk_pos, chunk] : chunks_) {
    if (!chunk.indexed) continue;  // rosbag never reads it
    try {
      check_chunk(chunk);
    } catch (const Finding& f) {
      const TimeKey t = std::min(chunk.start, earliest_entry(chunk));
      if (!state.damaged_chunk || t < (TimeKey{state.damaged_chunk->sec} << 32 | state.damaged_chunk->nsec)) {
        state.damaged_chunk = DamagedChunk{chunk_pos, static_cast<std::uint32_t>(t >> 32),
                                           static_cast<std::uint32_t>(t & 0xffffffffu), f.what()};
      }
    }
  }
  return state;
}

}  // namespace

BagFileState check_bag_file(const fs::path& path) {
  Walker walker(path);
  try {
    return walker.run();
  } catch (const Finding& f) {
    throw BagDamaged(f.what(), f.offset);
  }
}

}  // namespace yolotag::bag
