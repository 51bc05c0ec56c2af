// Linked into every program that uses kinevo_ui, in sanitizer builds only
// (KINEVO_SANITIZE, see ui/CMakeLists.txt): dlclose does nothing, so a shared
// library loaded at run time stays mapped until the process exits.
//
// Why: the Vulkan loader dlcloses the lavapipe driver in vkDestroyInstance.
// The driver's and LLVM's global state then lies in unmapped memory that
// LeakSanitizer no longer scans, and each block it pointed to is reported as
// an indirect leak from "<unknown module>" - a frame no suppression can name.
// With the driver still mapped those blocks are reachable again, and nothing
// of ours is hidden: there is no suppressions file. Newer loaders offer the
// same as VK_LOADER_DISABLE_DYNAMIC_LIBRARY_UNLOADING=1; Debian 12's 1.3.239
// does not.
//
// The definition in the executable comes first in symbol lookup, so the
// loader's and GLFW's dlclose calls land here and never reach libc or ASan's
// interceptor.
extern "C" int dlclose(void*) {
  return 0;
}
