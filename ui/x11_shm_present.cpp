#include "ui/x11_shm_present.h"

#include <sys/ipc.h>
#include <sys/shm.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
#include <X11/Xlib.h>
#include <X11/Xlibint.h>  // XESetWireToError and xError: the connection's own error conversion
#include <X11/Xutil.h>
#include <X11/extensions/XShm.h>
// Xlib's macros would rename core::Status and friends below.
#undef Status
#undef None
#undef Bool
#undef min  // Xlibint.h's
#undef max

namespace kinevo::ui {

// Xlib reports a protocol error to one process-wide handler whose default
// ends the process, and GLFW 3.3 puts that default back (XSetErrorHandler(NULL))
// every time it releases its own. A server that drops MIT-SHM, a segment it
// no longer knows or a window gone under us must not kill the editor, so our
// connection converts its errors itself: Xlib's per-connection wire-to-error
// table (XESetWireToError, every code) runs before any handler for every
// error however it arrives (a reply or the event queue), records it on the
// presenter and says "not an error to report". Set per connection, it
// survives whatever GLFW or anyone else does to the global handler. (The
// extension error hook, XESetError, would not do: Xlib consults it only for
// errors that arrive while waiting for a reply.)
namespace {

std::mutex g_registry_mutex;
std::vector<X11ShmPresenter::Impl*> g_registry;

int RecordError(Display* display, XErrorEvent* event, xError* wire);

}  // namespace

struct X11ShmPresenter::Impl {
  struct Segment {
    XShmSegmentInfo info{};
    XImage* image = nullptr;
    unsigned long sequence = 0;  // of its last XShmPutImage; 0: never put
    bool attached = false;
  };

  Display* display = nullptr;  // our own connection: GLFW's belongs to its event loop
  // The first X error on our connection since the last Check (RecordError).
  int error_code = 0, error_request = 0, error_minor = 0;
  // After an error: frames go through the X socket (XPutImage) from plain
  // buffers, as Mesa's swapchain would send them, and shared memory is no
  // longer used.
  bool socket = false;
  std::string failure;  // why, once; handed out by TakeFailure
  std::vector<std::vector<uint8_t>> plain;
  std::vector<XImage*> plain_images;
  Window window = 0;
  GC gc = nullptr;
  Visual* visual = nullptr;
  int depth = 0;
  PixelOrder order = PixelOrder::kBgra;
  int width = 0, height = 0;
  // Stable addresses: each XImage keeps a pointer to its XShmSegmentInfo.
  std::vector<std::unique_ptr<Segment>> segments;

  ~Impl() {
    Release();
    ReleasePlain();
    if (gc != nullptr) XFreeGC(display, gc);
    if (display != nullptr) XCloseDisplay(display);
    std::lock_guard<std::mutex> lock(g_registry_mutex);
    std::erase(g_registry, this);
  }

  void ReleasePlain() {
    for (XImage* image : plain_images) {
      image->data = nullptr;  // the vector's memory, not Xlib's to free
      XDestroyImage(image);
    }
    plain_images.clear();
    plain.clear();
  }

  void MakePlain(int count) {
    ReleasePlain();
    for (int k = 0; k < count; ++k) {
      plain.emplace_back(static_cast<size_t>(width) * static_cast<size_t>(height) * 4, 0);
      plain_images.push_back(XCreateImage(display, visual, static_cast<unsigned>(depth), ZPixmap, 0,
                                          reinterpret_cast<char*>(plain.back().data()),
                                          static_cast<unsigned>(width),
                                          static_cast<unsigned>(height), 32, width * 4));
    }
  }

  // Moves to the socket path after an X error, keeping the buffer count.
  void FallBack() {
    const int count = static_cast<int>(std::max(segments.size(), plain.size()));
    char what[160];
    std::snprintf(what, sizeof(what),
                  "X11 shared memory failed (X error %d on request %d.%d); presenting through "
                  "the X socket from now on",
                  error_code, error_request, error_minor);
    failure = what;
    socket = true;
    Release();
    XSync(display, False);  // errors of the release itself are recorded and dropped too
    error_code = 0;
    MakePlain(count);
  }

  // After a round trip: an error recorded since means shared memory is gone.
  void Check() {
    if (error_code != 0 && !socket) FallBack();
    error_code = 0;
  }

  void Release() {
    if (display != nullptr && !segments.empty()) XSync(display, False);
    for (std::unique_ptr<Segment>& owned : segments) {
      Segment& s = *owned;
      if (s.attached) XShmDetach(display, &s.info);
      if (s.image != nullptr) {
        s.image->data = nullptr;  // shared memory, not Xlib's to free
        XDestroyImage(s.image);
      }
      if (s.info.shmaddr != nullptr) shmdt(s.info.shmaddr);
    }
    if (display != nullptr && !segments.empty()) XSync(display, False);
    segments.clear();
  }

  core::Status AddSegment(int w, int h) {
    segments.push_back(std::make_unique<Segment>());
    Segment& s = *segments.back();
    s.image = XShmCreateImage(display, visual, static_cast<unsigned>(depth), ZPixmap, nullptr,
                              &s.info, static_cast<unsigned>(w), static_cast<unsigned>(h));
    if (s.image == nullptr) {
      segments.pop_back();
      return core::Status::Error("MIT-SHM: XShmCreateImage failed");
    }
    if (s.image->bits_per_pixel != 32 || s.image->bytes_per_line != w * 4) {
      s.image->data = nullptr;
      XDestroyImage(s.image);
      segments.pop_back();
      return core::Status::Error("MIT-SHM: the window's pixel format is not 32 bits per pixel");
    }
    const size_t bytes = static_cast<size_t>(s.image->bytes_per_line) * static_cast<size_t>(h);
    s.info.shmid = shmget(IPC_PRIVATE, bytes, IPC_CREAT | 0600);
    if (s.info.shmid < 0) {
      const int err = errno;
      s.image->data = nullptr;
      XDestroyImage(s.image);
      segments.pop_back();
      return core::Status::Error("MIT-SHM: shmget of " + std::to_string(bytes) +
                                 " bytes failed: " + std::strerror(err));
    }
    void* addr = shmat(s.info.shmid, nullptr, 0);
    if (addr == reinterpret_cast<void*>(-1)) {
      const int err = errno;
      shmctl(s.info.shmid, IPC_RMID, nullptr);
      s.image->data = nullptr;
      XDestroyImage(s.image);
      segments.pop_back();
      return core::Status::Error(std::string("MIT-SHM: shmat failed: ") + std::strerror(err));
    }
    s.info.shmaddr = static_cast<char*>(addr);
    s.image->data = s.info.shmaddr;
    s.info.readOnly = False;
    // XShmAttach fails asynchronously (BadAccess when the server cannot see
    // our memory, e.g. over the network): the round trip brings the error
    // to RecordError now.
    error_code = 0;
    XShmAttach(display, &s.info);
    XSync(display, False);
    // Marked for removal now: the segment disappears when both sides detach,
    // even if this process is killed.
    shmctl(s.info.shmid, IPC_RMID, nullptr);
    s.attached = error_code == 0;
    if (!s.attached) {
      const int code = error_code;
      error_code = 0;
      return core::Status::Error(
          "MIT-SHM: the X server cannot attach this process's shared memory (error " +
          std::to_string(code) + "; a remote display?)");
    }
    return core::Status::Ok();
  }
};

namespace {

int RecordError(Display* display, XErrorEvent*, xError* wire) {
  std::lock_guard<std::mutex> lock(g_registry_mutex);
  for (X11ShmPresenter::Impl* impl : g_registry) {
    if (impl->display != display) continue;
    if (impl->error_code == 0) {
      impl->error_code = wire->errorCode;
      impl->error_request = wire->majorCode;
      impl->error_minor = wire->minorCode;
    }
    break;
  }
  return 0;  // False, recorded: Xlib calls no error handler for it
}

}  // namespace

X11ShmPresenter::X11ShmPresenter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
X11ShmPresenter::~X11ShmPresenter() = default;

std::unique_ptr<X11ShmPresenter> X11ShmPresenter::Create(GLFWwindow* window, std::string* why_not) {
  auto fail = [why_not](const std::string& why) {
    if (why_not != nullptr) *why_not = why;
    return std::unique_ptr<X11ShmPresenter>();
  };
  Display* glfw_display = glfwGetX11Display();
  const Window xwindow = glfwGetX11Window(window);
  if (glfw_display == nullptr || xwindow == 0) return fail("the window is not an X11 window");
  auto impl = std::make_unique<Impl>();
  // Xvfb 21.1 hangs up on a few percent of connections made right after
  // another client left (tests/ui/x11_shm_present_check.cpp measures it):
  // a second try costs nothing.
  for (int attempt = 0; attempt < 3 && impl->display == nullptr; ++attempt) {
    impl->display = XOpenDisplay(DisplayString(glfw_display));
    if (impl->display == nullptr) usleep(10000);
  }
  if (impl->display == nullptr) return fail("cannot open a second connection to the X server");
  {
    std::lock_guard<std::mutex> lock(g_registry_mutex);
    g_registry.push_back(impl.get());
  }
  for (int code = 1; code < 256; ++code) XESetWireToError(impl->display, code, RecordError);
  if (!XShmQueryExtension(impl->display)) return fail("the X server has no MIT-SHM extension");
  XWindowAttributes attributes;
  if (!XGetWindowAttributes(impl->display, xwindow, &attributes)) {
    return fail("cannot read the window's attributes");
  }
  const Visual* v = attributes.visual;
  if (v == nullptr || v->c_class != TrueColor || (attributes.depth != 24 && attributes.depth != 32))
    return fail("the window's visual is not 24/32-bit TrueColor");
  if (ImageByteOrder(impl->display) != LSBFirst) return fail("the X server is big-endian");
  if (v->red_mask == 0xff0000 && v->green_mask == 0xff00 && v->blue_mask == 0xff) {
    impl->order = PixelOrder::kBgra;
  } else if (v->red_mask == 0xff && v->green_mask == 0xff00 && v->blue_mask == 0xff0000) {
    impl->order = PixelOrder::kRgba;
  } else {
    return fail("the window's visual has an unusual channel order");
  }
  impl->window = xwindow;
  impl->visual = attributes.visual;
  impl->depth = attributes.depth;
  impl->gc = XCreateGC(impl->display, xwindow, 0, nullptr);
  // A one-pixel probe: a server that cannot attach our memory says so now,
  // before the renderer commits to this path.
  if (core::Status probe = impl->AddSegment(1, 1); !probe) return fail(probe.message());
  impl->Release();
  return std::unique_ptr<X11ShmPresenter>(new X11ShmPresenter(std::move(impl)));
}

X11ShmPresenter::PixelOrder X11ShmPresenter::pixel_order() const {
  return impl_->order;
}

core::Status X11ShmPresenter::Resize(int width, int height, int count) {
  impl_->Release();
  impl_->width = width;
  impl_->height = height;
  if (impl_->socket) {
    impl_->MakePlain(count);
    return core::Status::Ok();
  }
  for (int k = 0; k < count; ++k) {
    if (core::Status s = impl_->AddSegment(width, height); !s) {
      impl_->Release();
      return s;
    }
  }
  return core::Status::Ok();
}

uint8_t* X11ShmPresenter::buffer(int k) {
  if (impl_->socket) return impl_->plain[static_cast<size_t>(k)].data();
  return reinterpret_cast<uint8_t*>(impl_->segments[static_cast<size_t>(k)]->info.shmaddr);
}

size_t X11ShmPresenter::buffer_bytes() const {
  return static_cast<size_t>(impl_->width) * static_cast<size_t>(impl_->height) * 4;
}

void X11ShmPresenter::WaitForServer(int k) {
  if (impl_->socket) return;  // XPutImage copied the pixels out already
  const Impl::Segment& s = *impl_->segments[static_cast<size_t>(k)];
  if (s.sequence != 0 && LastKnownRequestProcessed(impl_->display) < s.sequence) {
    XSync(impl_->display, False);
  }
  // Errors of earlier puts have arrived by now (Xlib reads them with every
  // reply); one means the server no longer takes our shared memory.
  impl_->Check();
}

std::string X11ShmPresenter::TakeFailure() {
  return std::exchange(impl_->failure, std::string());
}

bool X11ShmPresenter::using_socket() const {
  return impl_->socket;
}

void X11ShmPresenter::DetachOnServerForTest() {
  for (const std::unique_ptr<Impl::Segment>& s : impl_->segments) {
    if (s->attached) XShmDetach(impl_->display, &s->info);
    s->attached = false;
  }
  XFlush(impl_->display);
}

void X11ShmPresenter::Put(int k) {
  if (impl_->socket) {
    XPutImage(impl_->display, impl_->window, impl_->gc, impl_->plain_images[static_cast<size_t>(k)],
              0, 0, 0, 0, static_cast<unsigned>(impl_->width),
              static_cast<unsigned>(impl_->height));
    XFlush(impl_->display);
    return;
  }
  Impl::Segment& s = *impl_->segments[static_cast<size_t>(k)];
  s.sequence = NextRequest(impl_->display);
  XShmPutImage(impl_->display, impl_->window, impl_->gc, s.image, 0, 0, 0, 0,
               static_cast<unsigned>(impl_->width), static_cast<unsigned>(impl_->height), False);
  XFlush(impl_->display);
}

}  // namespace kinevo::ui
