#include "ui/x11_shm_present.h"

#include <sys/ipc.h>
#include <sys/shm.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XShm.h>
// Xlib's macros would rename core::Status and friends below.
#undef Status
#undef None
#undef Bool

namespace kinevo::ui {
namespace {

// XShmAttach fails asynchronously (BadAccess when the server cannot see our
// memory, e.g. over the network); the handler records it instead of Xlib's
// default of exiting the process. Installed only around the attach + sync.
int g_attach_error = 0;
int RecordAttachError(Display*, XErrorEvent* e) {
  g_attach_error = e->error_code;
  return 0;
}

}  // namespace

struct X11ShmPresenter::Impl {
  struct Segment {
    XShmSegmentInfo info{};
    XImage* image = nullptr;
    unsigned long sequence = 0;  // of its last XShmPutImage; 0: never put
    bool attached = false;
  };

  Display* display = nullptr;  // our own connection: GLFW's belongs to its event loop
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
    if (gc != nullptr) XFreeGC(display, gc);
    if (display != nullptr) XCloseDisplay(display);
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
    g_attach_error = 0;
    XErrorHandler previous = XSetErrorHandler(RecordAttachError);
    XShmAttach(display, &s.info);
    XSync(display, False);
    XSetErrorHandler(previous);
    // Marked for removal now: the segment disappears when both sides detach,
    // even if this process is killed.
    shmctl(s.info.shmid, IPC_RMID, nullptr);
    s.attached = g_attach_error == 0;
    if (!s.attached) {
      return core::Status::Error(
          "MIT-SHM: the X server cannot attach this process's shared memory (error " +
          std::to_string(g_attach_error) + "; a remote display?)");
    }
    return core::Status::Ok();
  }
};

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
  impl->display = XOpenDisplay(DisplayString(glfw_display));
  if (impl->display == nullptr) return fail("cannot open a second connection to the X server");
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
  for (int k = 0; k < count; ++k) {
    if (core::Status s = impl_->AddSegment(width, height); !s) {
      impl_->Release();
      return s;
    }
  }
  return core::Status::Ok();
}

uint8_t* X11ShmPresenter::buffer(int k) {
  return reinterpret_cast<uint8_t*>(impl_->segments[static_cast<size_t>(k)]->info.shmaddr);
}

size_t X11ShmPresenter::buffer_bytes() const {
  return static_cast<size_t>(impl_->width) * static_cast<size_t>(impl_->height) * 4;
}

void X11ShmPresenter::WaitForServer(int k) {
  const Impl::Segment& s = *impl_->segments[static_cast<size_t>(k)];
  if (s.sequence != 0 && LastKnownRequestProcessed(impl_->display) < s.sequence) {
    XSync(impl_->display, False);
  }
}

void X11ShmPresenter::Put(int k) {
  Impl::Segment& s = *impl_->segments[static_cast<size_t>(k)];
  s.sequence = NextRequest(impl_->display);
  XShmPutImage(impl_->display, impl_->window, impl_->gc, s.image, 0, 0, 0, 0,
               static_cast<unsigned>(impl_->width), static_cast<unsigned>(impl_->height), False);
  XFlush(impl_->display);
}

}  // namespace kinevo::ui
