// RealtimeOffset and ReceiveOrder: the receive stamps' conversion to MONOTONIC that both buses
// use. The vcan test in the VM (hil_tests/can) checks the same on real kernel stamps.
#include <gtest/gtest.h>
#include <time.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "legato/drivers/receive_clock.hpp"
#include "legato/drivers/socketcan_types.hpp"

namespace legato::drivers {
namespace {

TEST(RealtimeOffset, KeepsItsEstimateWhileReadingsAgreeAndTakesATighterOne) {
  RealtimeOffset o;
  EXPECT_FALSE(o.valid());
  o.accept(1'000'000, 800);
  ASSERT_TRUE(o.valid());
  EXPECT_EQ(o.offset(), 1'000'000);
  // Jitter within the gaps: the estimate stays, so stamps of consecutive batches keep their order.
  o.accept(1'001'000, 900);
  o.accept(999'500, 1'000);
  EXPECT_EQ(o.offset(), 1'000'000);
  EXPECT_EQ(o.error(), 800);
  o.accept(1'000'300, 200);  // tighter and agreeing
  EXPECT_EQ(o.offset(), 1'000'300);
  EXPECT_EQ(o.error(), 200);
}

TEST(RealtimeOffset, ATightReadingThatDisagreesIsAStepALooseOneNeverReplacesTheEstimate) {
  RealtimeOffset o;
  o.accept(5'000'000, 500);
  o.accept(5'000'000 + 3'000'000'000, 50'000);  // preempted between the reads: ignored
  EXPECT_EQ(o.offset(), 5'000'000);
  o.accept(5'000'000 - 1'000'000'000, 2'000);  // wall clock stepped back 1 s
  EXPECT_EQ(o.offset(), 5'000'000 - 1'000'000'000);
  EXPECT_EQ(o.error(), 2'000);
}

TEST(RealtimeOffset, MeasuresThisHostsClocks) {
  RealtimeOffset o;
  const TimeNs before = monotonic_now_ns();
  const TimeNs read = o.measure();
  const TimeNs after = monotonic_now_ns();
  ASSERT_TRUE(o.valid());
  EXPECT_GE(read, before);
  EXPECT_LE(read, after);
  timespec r{};
  clock_gettime(CLOCK_REALTIME, &r);
  const TimeNs real = static_cast<TimeNs>(r.tv_sec) * 1'000'000'000 + r.tv_nsec;
  const TimeNs mono = monotonic_now_ns();
  EXPECT_NEAR(static_cast<double>(real - mono), static_cast<double>(o.offset()), 1e6);
  EXPECT_GT(o.error(), 0);
}

TEST(ReceiveOrder, RaisesAStampBelowTheLastAndLowersOneAfterTheRead) {
  ReceiveOrder order;
  EXPECT_EQ(order.place(100, 200), 100);
  EXPECT_EQ(order.place(99, 200), 100);   // the offset moved up by 1 ns between two batches
  EXPECT_EQ(order.place(300, 250), 250);  // stamped after it was read: a wall-clock step
  EXPECT_EQ(order.place(260, 270), 260);
}

// The vcan failure this guards against: 10,000 frames ~100 ns apart read in batches, the offset
// re-read after each batch with +-1 us of jitter. The kept estimate alone keeps them in order
// (re-reading the offset per batch, as SocketCanBus did, sends stamps back by up to 2 us), so
// ReceiveOrder has nothing to move, and no stamp is more than the first reading's error off.
TEST(RealtimeOffset, BatchesReadWithAJitteryClockOffsetStayInOrder) {
  const TimeNs true_offset = 1'700'000'000'000'000'000;
  RealtimeOffset o;
  ReceiveOrder order;
  std::uint64_t state = 12345;
  auto jitter = [&state] {  // -1000..+1000 ns
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<TimeNs>((state >> 33) % 2001) - 1000;
  };
  TimeNs last = 0;
  TimeNs worst = 0;
  for (int batch = 0; batch < 300; ++batch) {
    const TimeNs read_mono = 1'000'000 + (batch + 1) * 3'300 + 1'000;
    o.accept(true_offset + jitter(), 1'000);
    for (int k = 0; k < 32; ++k) {
      const TimeNs mono = 1'000'000 + batch * 3'300 + k * 100;
      const TimeNs converted = mono + true_offset - o.offset();
      ASSERT_GE(converted, last) << "batch " << batch << ", frame " << k;
      ASSERT_EQ(order.place(converted, read_mono), converted);
      last = converted;
      worst = std::max(worst, converted > mono ? converted - mono : mono - converted);
    }
  }
  EXPECT_LE(worst, 1'000);
}

}  // namespace
}  // namespace legato::drivers
