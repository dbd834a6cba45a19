// Test sink that closes a loop: for every frame it publishes a value computed from the frame's
// ground-truth x into a FeedbackChannel<double>, as a controller sink sends commands to the
// simulated drone the source renders. The test source reads it back (`feedback`).
#include <chrono>
#include <random>
#include <thread>

#include "yolotag/feedback_channel.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/sink.hpp"

namespace {
using namespace yolotag;

class FeedbackSink final : public Sink {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_string("channel", "feedback").describe("name of the shared FeedbackChannel<double>");
    s.add_double("jitter_ms", 0.0).range(0, 100).describe("random sleep per frame, up to this long (perturbs timing)");
    return s;
  }
  void configure(const Params& p, const StageContext& c) override {
    channel_ = c.shared->get_or_create<FeedbackChannel<double>>(
        p.get_string("channel"), [] { return std::make_unique<FeedbackChannel<double>>(); });
    jitter_ms_ = p.get_double("jitter_ms");
  }
  void write(const FrameResult& r) override {
    if (jitter_ms_ > 0)
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(
          std::uniform_real_distribution<double>(0, jitter_ms_)(random_)));
    const double x = r.frame.gt_world_from_body ? r.frame.gt_world_from_body->translation().x() : 0.0;
    channel_->publish(r.index, 0.5 * x + 1.0);
  }

 private:
  std::shared_ptr<FeedbackChannel<double>> channel_;
  double jitter_ms_ = 0;
  std::mt19937 random_{std::random_device{}()};
};
}  // namespace

YOLOTAG_PLUGIN(FeedbackSink, "test_feedback_sink", yolotag::PluginKind::kSink, "0.1.0",
               "Publishes 0.5 * gt_x + 1 per frame into a feedback channel", yolotag::kNeedsNothing)
