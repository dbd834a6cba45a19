#pragma once
// A structural check of an ONNX file before OpenCV's importer reads it. OpenCV 4.6 trusts each
// tensor's declared shape: an initializer whose raw_data is shorter than its dims say is copied
// past its end (a heap overflow that fuzz_onnx found with one flipped bit). This walks the
// protobuf (model -> graph -> initializers, nodes -> attributes -> tensors, subgraphs) and checks
// every tensor's data against its shape and type, and that every node of the graph reads only
// names that exist before it (a dangling input made OpenCV dereference a null layer).

#include <string>

namespace yolotag::yolov8 {

// Throws std::runtime_error saying what is wrong (which tensor, declared vs present size).
void check_onnx_structure(const std::string& bytes);

}  // namespace yolotag::yolov8
