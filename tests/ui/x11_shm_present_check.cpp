// The X11 shared-memory presenter against a real X server: what it puts is
// what the server then shows in the window (read back with XGetImage through
// a separate connection). Needs a display; tests/CMakeLists.txt runs it
// under xvfb-run as the ctest entry ui.x11_shm_present.

#include <gtest/gtest.h>

#include <cstdint>
#include <unistd.h>
#include <memory>
#include <string>

#include "ui/x11_shm_present.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#undef Status
#undef None
#undef Bool

namespace kinevo::ui {
namespace {

struct Rgb {
  int r, g, b;
};

Rgb Pattern(int x, int y, int salt) {
  return {(x * 4 + salt) & 255, (y * 5) & 255, (128 + salt * 3) & 255};
}

void Fill(X11ShmPresenter& p, int k, int w, int h, int salt) {
  uint8_t* px = p.buffer(k);
  const bool bgra = p.pixel_order() == X11ShmPresenter::PixelOrder::kBgra;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Rgb c = Pattern(x, y, salt);
      uint8_t* q = px + (static_cast<size_t>(y) * w + x) * 4;
      q[0] = static_cast<uint8_t>(bgra ? c.b : c.r);
      q[1] = static_cast<uint8_t>(c.g);
      q[2] = static_cast<uint8_t>(bgra ? c.r : c.b);
      q[3] = 255;
    }
  }
}

int Channel(unsigned long pixel, unsigned long mask) {
  if (mask == 0) return 0;
  int shift = 0;
  while (((mask >> shift) & 1) == 0) ++shift;
  return static_cast<int>((pixel & mask) >> shift);
}

// Xvfb 21.1 hangs up on a few percent of connections made right after
// another client disconnected (measured here: 25 % of bare connect /
// disconnect loops, none with 20 ms between them), and these tests connect
// and disconnect all the time: retry, a few milliseconds apart.
Display* OpenDisplayRetrying(const char* name) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    if (Display* d = XOpenDisplay(name)) return d;
    usleep(5000);
  }
  return nullptr;
}

// Counts the window's pixels that differ from Pattern(salt), read from the
// server itself.
int MismatchedPixels(GLFWwindow* window, int w, int h, int salt) {
  Display* display = OpenDisplayRetrying(DisplayString(glfwGetX11Display()));
  if (display == nullptr) return -1;
  XImage* image = XGetImage(display, glfwGetX11Window(window), 0, 0, static_cast<unsigned>(w),
                            static_cast<unsigned>(h), AllPlanes, ZPixmap);
  if (image == nullptr) {
    XCloseDisplay(display);
    return -1;
  }
  int bad = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const unsigned long v = XGetPixel(image, x, y);
      const Rgb want = Pattern(x, y, salt);
      if (Channel(v, image->red_mask) != want.r || Channel(v, image->green_mask) != want.g ||
          Channel(v, image->blue_mask) != want.b) {
        ++bad;
      }
    }
  }
  XDestroyImage(image);
  XCloseDisplay(display);
  return bad;
}

class X11ShmPresentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // See OpenDisplayRetrying: the last test's glfwTerminate just disconnected.
    bool initialised = false;
    for (int attempt = 0; attempt < 50 && !initialised; ++attempt) {
      initialised = glfwInit() == GLFW_TRUE;
      if (!initialised) usleep(5000);
    }
    ASSERT_TRUE(initialised) << "no X display: run under xvfb-run";
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    window_ = glfwCreateWindow(kW, kH, "x11_shm_present_check", nullptr, nullptr);
    ASSERT_NE(window_, nullptr);
    std::string why;
    presenter_ = X11ShmPresenter::Create(window_, &why);
    ASSERT_NE(presenter_, nullptr) << why;
  }
  void TearDown() override {
    presenter_.reset();
    if (window_ != nullptr) glfwDestroyWindow(window_);
    glfwTerminate();
  }
  static constexpr int kW = 96, kH = 64;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<X11ShmPresenter> presenter_;
};

TEST_F(X11ShmPresentTest, ThePutBufferIsWhatTheWindowShows) {
  ASSERT_TRUE(presenter_->Resize(kW, kH, 2));
  EXPECT_EQ(presenter_->buffer_bytes(), static_cast<size_t>(kW) * kH * 4);
  Fill(*presenter_, 0, kW, kH, 0);
  presenter_->Put(0);
  presenter_->WaitForServer(0);
  EXPECT_EQ(MismatchedPixels(window_, kW, kH, 0), 0);
}

TEST_F(X11ShmPresentTest, BuffersAlternateWithoutMixing) {
  ASSERT_TRUE(presenter_->Resize(kW, kH, 2));
  Fill(*presenter_, 0, kW, kH, 7);
  Fill(*presenter_, 1, kW, kH, 40);
  presenter_->Put(1);
  presenter_->WaitForServer(1);
  EXPECT_EQ(MismatchedPixels(window_, kW, kH, 40), 0);
  presenter_->Put(0);
  presenter_->WaitForServer(0);
  EXPECT_EQ(MismatchedPixels(window_, kW, kH, 7), 0);
  // Rewriting a buffer after WaitForServer changes only what is put next.
  Fill(*presenter_, 1, kW, kH, 90);
  EXPECT_EQ(MismatchedPixels(window_, kW, kH, 7), 0);
  presenter_->Put(1);
  presenter_->WaitForServer(1);
  EXPECT_EQ(MismatchedPixels(window_, kW, kH, 90), 0);
}

TEST_F(X11ShmPresentTest, ResizeMakesBuffersOfTheNewSize) {
  ASSERT_TRUE(presenter_->Resize(kW, kH, 2));
  presenter_->Put(0);
  ASSERT_TRUE(presenter_->Resize(kW / 2, kH / 2, 3));  // waits for the old Put first
  EXPECT_EQ(presenter_->buffer_bytes(), static_cast<size_t>(kW / 2) * (kH / 2) * 4);
  Fill(*presenter_, 2, kW / 2, kH / 2, 11);
  presenter_->Put(2);
  presenter_->WaitForServer(2);
  EXPECT_EQ(MismatchedPixels(window_, kW / 2, kH / 2, 11), 0);
}

// A server that stops taking our shared memory mid-session (here: it was
// told to detach every segment, so the next XShmPutImage is a BadShmSeg
// error): the process lives on, the failure is said once, and the frames
// after it reach the window through the X socket.
TEST_F(X11ShmPresentTest, AnXErrorMidSessionFallsBackToTheSocketAndKeepsShowingFrames) {
  ASSERT_TRUE(presenter_->Resize(kW, kH, 2));
  Fill(*presenter_, 0, kW, kH, 3);
  presenter_->Put(0);
  presenter_->WaitForServer(0);
  ASSERT_EQ(MismatchedPixels(window_, kW, kH, 3), 0);
  EXPECT_TRUE(presenter_->TakeFailure().empty());

  presenter_->DetachOnServerForTest();
  presenter_->Put(1);            // refused by the server: an X error, not an exit
  presenter_->WaitForServer(1);  // the error arrives with the round trip
  EXPECT_TRUE(presenter_->using_socket());
  const std::string failure = presenter_->TakeFailure();
  EXPECT_NE(failure.find("X11 shared memory failed (X error"), std::string::npos) << failure;
  EXPECT_NE(failure.find("through the X socket"), std::string::npos) << failure;
  EXPECT_TRUE(presenter_->TakeFailure().empty());  // said once

  // The same buffers, now plain memory, reach the window.
  EXPECT_EQ(presenter_->buffer_bytes(), static_cast<size_t>(kW) * kH * 4);
  for (int k = 0; k < 2; ++k) {
    Fill(*presenter_, k, kW, kH, 50 + k);
    presenter_->WaitForServer(k);
    presenter_->Put(k);
    XSync(glfwGetX11Display(), False);
    // The socket put reaches the server before our reading connection asks.
    int bad = MismatchedPixels(window_, kW, kH, 50 + k);
    for (int tries = 0; bad != 0 && tries < 20; ++tries)
      bad = MismatchedPixels(window_, kW, kH, 50 + k);
    EXPECT_EQ(bad, 0) << "buffer " << k;
  }
  // A resize keeps the socket path.
  ASSERT_TRUE(presenter_->Resize(kW / 2, kH / 2, 2));
  EXPECT_TRUE(presenter_->using_socket());
  Fill(*presenter_, 0, kW / 2, kH / 2, 9);
  presenter_->Put(0);
  int bad = MismatchedPixels(window_, kW / 2, kH / 2, 9);
  for (int tries = 0; bad != 0 && tries < 20; ++tries)
    bad = MismatchedPixels(window_, kW / 2, kH / 2, 9);
  EXPECT_EQ(bad, 0);
}

// GLFW 3.3 resets Xlib's global error handler to the default (which exits)
// whenever it releases its own; our connection's errors must not reach it.
TEST_F(X11ShmPresentTest, ErrorsSurviveTheDefaultGlobalHandler) {
  XSetErrorHandler(nullptr);  // what glfw's _glfwReleaseErrorHandlerX11 does
  ASSERT_TRUE(presenter_->Resize(kW, kH, 2));
  presenter_->DetachOnServerForTest();
  presenter_->Put(0);
  presenter_->WaitForServer(0);  // with the default handler an error here would exit
  EXPECT_TRUE(presenter_->using_socket());
}

}  // namespace
}  // namespace kinevo::ui
