#include "ui/frame_pacing.h"

#include <gtest/gtest.h>

namespace kinevo::ui {
namespace {

// Idle frames until the pacer lets the editor sleep.
int FramesUntilSleep(FramePacer& p) {
  int frames = 0;
  while (p.WaitSeconds(false) == 0.0) {
    p.AfterWait(0.0, 0.0);
    if (++frames > 1000) return -1;
  }
  return frames;
}

TEST(FramePacer, DrawsAWhileAfterStartThenSleeps) {
  FramePacer p;
  EXPECT_EQ(FramesUntilSleep(p), FramePacer::kAwakeFrames);
  EXPECT_DOUBLE_EQ(p.WaitSeconds(false), FramePacer::kIdleTimeout);
  EXPECT_FALSE(p.awake());
}

TEST(FramePacer, NeverSleepsWhileBusy) {
  FramePacer p;
  for (int i = 0; i < 500; ++i) {
    ASSERT_EQ(p.WaitSeconds(true), 0.0) << "frame " << i;
    p.AfterWait(0.0, 0.0);
  }
  // Busy ended (playback stopped): the last busy frame counts as the first
  // of kAwakeFrames settling frames, then it sleeps.
  EXPECT_EQ(FramesUntilSleep(p), FramePacer::kAwakeFrames - 1);
}

TEST(FramePacer, InputCuttingTheWaitShortWakesIt) {
  FramePacer p;
  FramesUntilSleep(p);
  const double timeout = p.WaitSeconds(false);
  p.AfterWait(timeout, 0.01);  // an event arrived after 10 ms
  EXPECT_TRUE(p.awake());
  EXPECT_EQ(FramesUntilSleep(p), FramePacer::kAwakeFrames);
}

TEST(FramePacer, ATimedOutWaitKeepsItAsleep) {
  FramePacer p;
  FramesUntilSleep(p);
  const double timeout = p.WaitSeconds(false);
  p.AfterWait(timeout, timeout);  // nothing happened: one frame for jobs, then sleep again
  EXPECT_FALSE(p.awake());
  EXPECT_DOUBLE_EQ(p.WaitSeconds(false), FramePacer::kIdleTimeout);
}

}  // namespace
}  // namespace kinevo::ui
