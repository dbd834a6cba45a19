// Example plugin: writes each frame's pose as one JSON object per line (JSON Lines), a format
// that log shippers and notebooks read directly.
#include <cstdio>
#include <fstream>

#include <yolotag/yolotag.hpp>

namespace {

class JsonlSink final : public yolotag::Sink {
 public:
  static yolotag::ParamSchema schema() {
    yolotag::ParamSchema s;
    s.add_path("path").describe("JSON Lines file to write");
    s.add_bool("only_valid", false).describe("skip frames without a pose");
    return s;
  }

  void configure(const yolotag::Params& params, const yolotag::StageContext&) override {
    path_ = params.get_path("path");
    only_valid_ = params.get_bool("only_valid");
    out_.open(path_);
    if (!out_) throw yolotag::ConfigError("path", "cannot create " + path_.string());
  }

  void write(const yolotag::FrameResult& r) override {
    const bool valid = r.pose && r.pose->valid;
    if (only_valid_ && !valid) return;
    char line[256];
    if (valid) {
      const yolotag::PoseXyzYaw p = r.pose->xyz_yaw();
      std::snprintf(line, sizeof line,
                    "{\"frame\": %llu, \"t\": %.6f, \"valid\": true, \"x\": %.6f, \"y\": %.6f, \"z\": %.6f, \"yaw\": %.6f}\n",
                    static_cast<unsigned long long>(r.index), r.frame.t, p.x, p.y, p.z, p.yaw);
    } else {
      std::snprintf(line, sizeof line, "{\"frame\": %llu, \"t\": %.6f, \"valid\": false}\n",
                    static_cast<unsigned long long>(r.index), r.frame.t);
    }
    out_ << line;
  }

  void close() override {
    out_.flush();
    if (!out_) throw yolotag::StageError("", "writing " + path_.string() + " failed");
  }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  bool only_valid_ = false;
};

}  // namespace

YOLOTAG_PLUGIN(JsonlSink, "jsonl", yolotag::PluginKind::kSink, "1.0.0",
               "Writes poses as JSON Lines", yolotag::kNeedsNothing)
