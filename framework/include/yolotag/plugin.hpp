#pragma once
// The plugin ABI. A plugin is a shared library exporting one C symbol,
// `yolotag_plugin_descriptor`, that returns a pointer to a static PluginDescriptor.
// The runtime reads `abi_version` (always the first field, at every ABI version) before it
// touches anything else, and refuses a library built against another ABI.
//
// Usage, in one .cpp of the plugin:
//   YOLOTAG_PLUGIN(MySink, "my_sink", yolotag::PluginKind::kSink, "1.0.0", "what it does",
//                  yolotag::kNeedsNothing)
// where MySink has a default constructor and `static yolotag::ParamSchema schema();`.
//
// One library may declare several plugins that share its code (GStreamer's habit: one plugin
// library, several elements), e.g. the `epnp` and `ippe` solvers:
//   YOLOTAG_PLUGINS(YOLOTAG_DESCRIBE(EpnpSolver, "epnp", yolotag::PluginKind::kSolver, ...),
//                   YOLOTAG_DESCRIBE(IppeSolver, "ippe", yolotag::PluginKind::kSolver, ...))
// The library then exports `yolotag_plugin_descriptors` instead, a PluginDescriptorSet; the
// loader checks each descriptor as it checks a single one.

#include <cstdint>

#include "yolotag/params.hpp"
#include "yolotag/stage.hpp"

namespace yolotag {

// Bump on any change to the descriptor, the stage interfaces or the data types they pass.
constexpr std::uint32_t kAbiVersion = 5;

// What a stage needs from the pipeline's static world, and what a source can bring itself;
// checked during validation and again when the stages are made (make_stage.hpp).
enum PluginNeeds : std::uint32_t {
  kNeedsNothing = 0,
  kNeedsCamera = 1u << 0,
  kNeedsMap = 1u << 1,
  // A source whose input may carry its own calibration (a bag's camera_info): stages that need
  // the camera are then accepted without `camera:`, and checked once the source is configured.
  kMayProvideCamera = 1u << 2,
  // A detector that uses where the map's markers must appear in each frame
  // (marker_prediction.hpp): the runtime then calls Detector::detect_with_prediction with the
  // prediction from the poses of the frames before (docs/architecture.md, "Map-guided
  // tracking"). It needs no camera or map itself; without them (or without a solver) every
  // prediction asks for a full search.
  kUsesPrediction = 1u << 3,
};

struct PluginDescriptor {
  std::uint32_t abi_version;  // == kAbiVersion of the SDK the plugin was built with
  const char* name;           // [a-z][a-z0-9_]*, unique among plugins of all kinds
  std::uint32_t kind;         // a PluginKind value
  const char* version;        // the plugin's own version, free text ("1.2.0")
  const char* description;    // one line
  std::uint32_t needs;        // PluginNeeds bits
  ParamSchema (*schema)();    // the parameters, declared once
  Stage* (*create)();         // a new, unconfigured stage; the runtime owns it
};

// The plugins of a library that declares several. abi_version first, as in a descriptor.
struct PluginDescriptorSet {
  std::uint32_t abi_version;  // == kAbiVersion
  std::uint32_t count;
  const PluginDescriptor* const* descriptors;  // count entries
};

}  // namespace yolotag

extern "C" {
using yolotag_plugin_descriptor_fn = const yolotag::PluginDescriptor* (*)();
using yolotag_plugin_descriptors_fn = const yolotag::PluginDescriptorSet* (*)();
}

#define YOLOTAG_PLUGIN_ENTRY_SYMBOL "yolotag_plugin_descriptor"
#define YOLOTAG_PLUGIN_SET_ENTRY_SYMBOL "yolotag_plugin_descriptors"

// One descriptor, for YOLOTAG_PLUGINS: a pointer to a static PluginDescriptor.
#define YOLOTAG_DESCRIBE(CLASS, NAME, KIND, VERSION, DESCRIPTION, NEEDS)                       \
  []() -> const ::yolotag::PluginDescriptor* {                                                 \
    static const ::yolotag::PluginDescriptor descriptor{                                       \
        ::yolotag::kAbiVersion, NAME, static_cast<std::uint32_t>(KIND), VERSION, DESCRIPTION,   \
        static_cast<std::uint32_t>(NEEDS), &CLASS::schema,                                    \
        []() -> ::yolotag::Stage* { return new CLASS(); }};                                     \
    return &descriptor;                                                                        \
  }()

#define YOLOTAG_PLUGINS(...)                                                                   \
  extern "C" __attribute__((visibility("default"))) const ::yolotag::PluginDescriptorSet*     \
  yolotag_plugin_descriptors() {                                                               \
    static const ::yolotag::PluginDescriptor* const list[] = {__VA_ARGS__};                    \
    static const ::yolotag::PluginDescriptorSet set{                                           \
        ::yolotag::kAbiVersion, static_cast<std::uint32_t>(sizeof(list) / sizeof(list[0])), list}; \
    return &set;                                                                               \
  }

#define YOLOTAG_PLUGIN(CLASS, NAME, KIND, VERSION, DESCRIPTION, NEEDS)                        \
  extern "C" __attribute__((visibility("default"))) const ::yolotag::PluginDescriptor*      \
  yolotag_plugin_descriptor() {                                                              \
    static const ::yolotag::PluginDescriptor descriptor{                                     \
        ::yolotag::kAbiVersion, NAME, static_cast<std::uint32_t>(KIND), VERSION, DESCRIPTION, \
        static_cast<std::uint32_t>(NEEDS), &CLASS::schema,                                  \
        []() -> ::yolotag::Stage* { return new CLASS(); }};                                   \
    return &descriptor;                                                                      \
  }
