#pragma once

// Shows rendered frames in an X11 window through the MIT-SHM extension: the
// X server copies each frame out of shared memory instead of receiving it
// over its socket.
//
// Why: with a CPU Vulkan device (Mesa's lavapipe) and an X server without
// DRI3 (Xvfb, VNC servers, remote desktops), Mesa 22.3's X11 swapchain
// renders every frame into one image and sends it with a synchronous
// xcb_put_image, 3.7 MB per 1280x720 frame through the socket, about 10 ms on
// a 2-core machine during which nothing rasterises. The renderer draws
// exactly as before; only the last step, handing finished pixels to the
// window, goes through shared memory (see docs/RENDERING.md and
// docs/PERFORMANCE.md). With a GPU, or where this is unavailable, the
// renderer presents through its Vulkan swapchain.
//
// No X11 header leaks out of this file: Xlib's macros (Status, None, Bool)
// collide with ours.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/base/status.h"

struct GLFWwindow;

namespace kinevo::ui {

class X11ShmPresenter {
 public:
  // Byte order of a pixel in the shared buffers.
  enum class PixelOrder { kBgra, kRgba };

  // A presenter for `window`, or nullptr with the reason in *why_not when the
  // window is not an X11 window, its server has no usable MIT-SHM (a remote
  // server cannot attach our memory) or its visual is not 24/32-bit TrueColor.
  static std::unique_ptr<X11ShmPresenter> Create(GLFWwindow* window, std::string* why_not);
  ~X11ShmPresenter();
  X11ShmPresenter(const X11ShmPresenter&) = delete;
  X11ShmPresenter& operator=(const X11ShmPresenter&) = delete;

  PixelOrder pixel_order() const;

  // (Re)creates `count` shared buffers of width x height pixels, 4 bytes each,
  // rows top to bottom with no padding. Waits for the server to finish with
  // the old ones first.
  core::Status Resize(int width, int height, int count);
  uint8_t* buffer(int k);
  size_t buffer_bytes() const;

  // Blocks until the server has finished reading buffer k (its last Put), so
  // it can be written again. An X error since the last call (the server
  // dropped MIT-SHM or our segment, the window went away) never ends the
  // process: the presenter then sends frames through the X socket instead
  // (XPutImage from plain buffers, as Mesa's swapchain does here), and
  // TakeFailure says so once.
  void WaitForServer(int k);
  // Asks the server to copy buffer k into the window; returns at once.
  void Put(int k);
  // Why shared memory was given up, once ("" otherwise); the editor logs it.
  std::string TakeFailure();
  bool using_socket() const;
  // For the test of a server that refuses our memory mid-session: the
  // server detaches every segment, so the next Put fails there.
  void DetachOnServerForTest();

  struct Impl;  // public for the connection's error hook in the .cpp

 private:
  explicit X11ShmPresenter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinevo::ui
