#pragma once
// RegionDecoders for markers examined in parallel: a libapriltag detector keeps per-call state
// and must not decode two crops at once, so each worker borrows one of its own. The pool makes
// a decoder when none is free (as many as ever ran at once) and keeps it for the next frame.

#include <functional>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "region_decoder.hpp"

namespace yolotag::yolov8 {

class RegionDecoderPool {
 public:
  using Make = std::function<std::unique_ptr<RegionDecoder>()>;
  explicit RegionDecoderPool(Make make) : make_(std::move(make)) {}

  // A decoder for one worker's use until the lease ends.
  class Lease {
   public:
    Lease(RegionDecoderPool* pool, std::unique_ptr<RegionDecoder> d) : pool_(pool), decoder_(std::move(d)) {}
    Lease(Lease&& o) noexcept : pool_(o.pool_), decoder_(std::move(o.decoder_)) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Lease& operator=(Lease&&) = delete;
    ~Lease() {
      if (decoder_) pool_->give_back(std::move(decoder_));
    }
    const RegionDecoder* get() const { return decoder_.get(); }

   private:
    RegionDecoderPool* pool_;
    std::unique_ptr<RegionDecoder> decoder_;
  };

  Lease borrow() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<RegionDecoder> d = std::move(free_.back());
        free_.pop_back();
        return Lease(this, std::move(d));
      }
    }
    return Lease(this, make_());  // outside the lock: building the family's tables takes a while
  }

 private:
  void give_back(std::unique_ptr<RegionDecoder> d) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(d));
  }

  Make make_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<RegionDecoder>> free_;
};

}  // namespace yolotag::yolov8
