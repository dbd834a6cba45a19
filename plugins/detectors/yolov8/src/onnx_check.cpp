#include "onnx_check.hpp"

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace yolotag::yolov8 {

namespace {

// The protobuf wire format (https://protobuf.dev/programming-guides/encoding/), only as far as
// walking the fields of a message needs.
struct Field {
  std::uint32_t number = 0;
  int wire = 0;
  std::uint64_t value = 0;  // varint / fixed value
  const std::uint8_t* data = nullptr;  // length-delimited payload
  std::size_t size = 0;
};

class Reader {
 public:
  Reader(const std::uint8_t* p, std::size_t n) : p_(p), end_(p + n) {}
  bool done() const { return p_ == end_; }

  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p_ == end_) throw std::runtime_error("truncated varint");
      const std::uint8_t b = *p_++;
      v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
    throw std::runtime_error("varint longer than 10 bytes");
  }

  Field next() {
    Field f;
    const std::uint64_t key = varint();
    f.number = static_cast<std::uint32_t>(key >> 3);
    f.wire = static_cast<int>(key & 7);
    switch (f.wire) {
      case 0: f.value = varint(); break;
      case 1: take(8, f); break;
      case 5: take(4, f); break;
      case 2: {
        const std::uint64_t n = varint();
        if (n > static_cast<std::uint64_t>(end_ - p_)) throw std::runtime_error("field runs past the end of its message");
        take(static_cast<std::size_t>(n), f);
        break;
      }
      default: throw std::runtime_error("unsupported protobuf wire type " + std::to_string(f.wire));
    }
    return f;
  }

 private:
  void take(std::size_t n, Field& f) {
    if (n > static_cast<std::size_t>(end_ - p_)) throw std::runtime_error("truncated field");
    f.data = p_;
    f.size = n;
    p_ += n;
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

// Values in a repeated scalar field: packed (one length-delimited run) or one field each.
std::uint64_t count_scalars(const Field& f, int element_wire) {
  if (f.wire != 2) {
    if (f.wire != element_wire) throw std::runtime_error("repeated field of the wrong wire type");
    return 1;
  }
  if (element_wire == 5) {
    if (f.size % 4) throw std::runtime_error("packed fixed32 data of odd length");
    return f.size / 4;
  }
  if (element_wire == 1) {
    if (f.size % 8) throw std::runtime_error("packed fixed64 data of odd length");
    return f.size / 8;
  }
  Reader r(f.data, f.size);
  std::uint64_t n = 0;
  while (!r.done()) {
    r.varint();
    ++n;
  }
  return n;
}

// Bytes per element of an ONNX TensorProto.DataType (0: not a fixed-size type).
int element_size(std::uint64_t type) {
  switch (type) {
    case 1: case 6: case 12: return 4;          // FLOAT, INT32, UINT32
    case 2: case 3: case 9: return 1;           // UINT8, INT8, BOOL
    case 4: case 5: case 10: case 16: return 2;  // UINT16, INT16, FLOAT16, BFLOAT16
    case 7: case 11: case 13: case 14: return 8; // INT64, DOUBLE, UINT64, COMPLEX64
    case 15: return 16;                          // COMPLEX128
    default: return 0;
  }
}

std::string tensor_name(const std::string& name) { return name.empty() ? "a tensor without a name" : "tensor '" + name + "'"; }

void check_tensor(const std::uint8_t* p, std::size_t n) {
  Reader r(p, n);
  std::uint64_t type = 0, numel = 1, floats = 0, int32s = 0, int64s = 0, doubles = 0, uint64s = 0, strings = 0;
  std::uint64_t raw = 0;
  bool has_raw = false, external = false;
  std::string name;
  while (!r.done()) {
    const Field f = r.next();
    switch (f.number) {
      case 1: {  // dims
        auto dim = [&](std::uint64_t v) {
          const auto d = static_cast<std::int64_t>(v);
          if (d < 0) throw std::runtime_error("negative dimension");
          if (d != 0 && numel > (std::uint64_t{1} << 40) / static_cast<std::uint64_t>(d))
            throw std::runtime_error("more than 2^40 elements");
          numel *= static_cast<std::uint64_t>(d);
        };
        if (f.wire == 2) {
          Reader d(f.data, f.size);
          while (!d.done()) dim(d.varint());
        } else if (f.wire == 0) {
          dim(f.value);
        } else {
          throw std::runtime_error("dims of the wrong wire type");
        }
        break;
      }
      case 2: type = f.value; break;
      case 4: floats += count_scalars(f, 5); break;
      case 5: int32s += count_scalars(f, 0); break;
      case 6: ++strings; break;
      case 7: int64s += count_scalars(f, 0); break;
      case 8: if (f.wire == 2) name.assign(reinterpret_cast<const char*>(f.data), f.size); break;
      case 9: has_raw = true; raw = f.size; break;
      case 10: doubles += count_scalars(f, 1); break;
      case 11: uint64s += count_scalars(f, 0); break;
      case 14: external = f.value == 1; break;
      default: break;
    }
  }
  if (external) throw std::runtime_error(tensor_name(name) + " keeps its data in an external file, which is not supported");
  if (type == 8) {  // STRING
    if (strings != numel) throw std::runtime_error(tensor_name(name) + ": " + std::to_string(strings) + " strings for " + std::to_string(numel) + " elements");
    return;
  }
  const int size = element_size(type);
  if (size == 0) throw std::runtime_error(tensor_name(name) + " has unknown data type " + std::to_string(type));
  const std::uint64_t want = numel * static_cast<std::uint64_t>(size);
  if (has_raw) {
    if (raw != want)
      throw std::runtime_error(tensor_name(name) + ": raw_data holds " + std::to_string(raw) + " bytes, its shape and type need " + std::to_string(want));
    return;
  }
  std::uint64_t have = 0, per = 1;
  switch (type) {
    case 1: have = floats; break;
    case 14: have = floats; per = 2; break;
    case 11: have = doubles; break;
    case 15: have = doubles; per = 2; break;
    case 7: have = int64s; break;
    case 12: case 13: have = uint64s; break;
    default: have = int32s; break;  // INT32, INT16, INT8, UINT16, UINT8, BOOL, FLOAT16, BFLOAT16
  }
  if (have != numel * per)
    throw std::runtime_error(tensor_name(name) + ": " + std::to_string(have) + " values, its shape needs " + std::to_string(numel * per));
}

void check_graph(const std::uint8_t* p, std::size_t n, int depth);

void check_attribute(const std::uint8_t* p, std::size_t n, int depth) {
  Reader r(p, n);
  while (!r.done()) {
    const Field f = r.next();
    if (f.wire != 2) continue;
    if (f.number == 5 || f.number == 10) check_tensor(f.data, f.size);  // t, tensors
    if (f.number == 6 || f.number == 11) check_graph(f.data, f.size, depth + 1);  // g, graphs
  }
}

std::string string_field(const std::uint8_t* p, std::size_t n, std::uint32_t number) {
  Reader r(p, n);
  std::string out;
  while (!r.done()) {
    const Field f = r.next();
    if (f.number == number && f.wire == 2) out.assign(reinterpret_cast<const char*>(f.data), f.size);
  }
  return out;
}

void check_graph(const std::uint8_t* p, std::size_t n, int depth) {
  if (depth > 8) throw std::runtime_error("subgraphs nested more than 8 deep");
  // Names a node may read: graph inputs, initializers (first pass: they may follow the nodes in
  // the file), then the outputs of the nodes before it. OpenCV dereferences a null layer for a
  // name that is none of these (fuzz_onnx: a SEGV). Subgraphs may read their parent's names:
  // only the top-level graph is checked for them.
  std::set<std::string> known;
  {
    Reader r(p, n);
    while (!r.done()) {
      const Field f = r.next();
      if (f.wire != 2) continue;
      if (f.number == 5) {  // initializer
        check_tensor(f.data, f.size);
        known.insert(string_field(f.data, f.size, 8));
      }
      if (f.number == 11) known.insert(string_field(f.data, f.size, 1));  // input (ValueInfoProto.name)
    }
  }
  Reader r(p, n);
  while (!r.done()) {
    const Field f = r.next();
    if (f.wire != 2 || f.number != 1) continue;  // node
    std::vector<std::string> outputs;
    Reader node(f.data, f.size);
    while (!node.done()) {
      const Field a = node.next();
      if (a.wire != 2) continue;
      const std::string name(reinterpret_cast<const char*>(a.data), a.size);
      if (a.number == 1 && depth == 0 && !name.empty() && !known.count(name))
        throw std::runtime_error("a node reads '" + name + "', which is no graph input, initializer or earlier node's output");
      if (a.number == 2) outputs.push_back(name);
      if (a.number == 5) check_attribute(a.data, a.size, depth);
    }
    known.insert(outputs.begin(), outputs.end());
  }
}

}  // namespace

void check_onnx_structure(const std::string& bytes) {
  Reader r(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  bool graph = false;
  while (!r.done()) {
    const Field f = r.next();
    if (f.number == 7 && f.wire == 2) {
      check_graph(f.data, f.size, 0);
      graph = true;
    }
  }
  if (!graph) throw std::runtime_error("no graph (not an ONNX model?)");
}

}  // namespace yolotag::yolov8
