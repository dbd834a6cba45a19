// The queue between two stage threads (framework/src/bounded_queue.hpp), with real threads on
// both ends: what ThreadSanitizer checks in the TSan tree (.ci/sanitize) besides the runner.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "bounded_queue.hpp"

using yolotag::detail::BoundedQueue;

TEST(BoundedQueue, LosslessDeliversEveryItemInOrderAcrossThreads) {
  BoundedQueue<std::vector<int>> q(3, false);
  constexpr int kItems = 20000;
  std::thread producer([&] {
    for (int i = 0; i < kItems; ++i) ASSERT_TRUE(q.push(std::vector<int>(4, i)));
    q.close();
  });
  int expected = 0;
  while (auto item = q.pop()) {
    ASSERT_EQ(item->size(), 4u);
    ASSERT_EQ((*item)[3], expected);
    ++expected;
  }
  producer.join();
  EXPECT_EQ(expected, kItems);
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(BoundedQueue, KeepLatestCountsEveryDropAndKeepsTheOrder) {
  BoundedQueue<int> q(2, true);
  constexpr int kItems = 20000;
  std::thread producer([&] {
    for (int i = 0; i < kItems; ++i) ASSERT_TRUE(q.push(i));
    q.close();
  });
  std::uint64_t popped = 0;
  int last = -1;
  while (auto item = q.pop()) {
    ASSERT_GT(*item, last);  // drops remove the oldest: what is left stays in order
    last = *item;
    ++popped;
    if (popped % 64 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // a slow consumer
  }
  producer.join();
  EXPECT_EQ(last, kItems - 1) << "the newest item is never the one dropped";
  EXPECT_EQ(popped + q.dropped(), static_cast<std::uint64_t>(kItems));
}

TEST(BoundedQueue, AConsumerClosingUnblocksAProducerWaitingOnAFullQueue) {
  BoundedQueue<int> q(1, false);
  ASSERT_TRUE(q.push(1));
  std::atomic<bool> returned{false};
  bool accepted = true;
  std::thread producer([&] {
    accepted = q.push(2);  // blocks: the queue is full
    returned = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(returned.load());
  q.close();
  producer.join();
  EXPECT_TRUE(returned.load());
  EXPECT_FALSE(accepted) << "a push after the consumer gave up must say so";
  EXPECT_EQ(q.pop(), std::optional<int>(1)) << "items already queued can still be popped";
  EXPECT_EQ(q.pop(), std::nullopt);
}
