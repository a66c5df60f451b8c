// Linked into every executable of a sanitizer build (GLINT_SANITIZE): dlclose does nothing, so the
// libraries the Vulkan loader opens (the lavapipe driver, the validation layer) and the loader itself
// stay mapped until the process ends.
//
// Why: LeakSanitizer looks for leaks at exit, after vkDestroyInstance has unloaded them. Once a library
// is unmapped, the heap blocks that only its globals pointed to look leaked, and the stacks of
// allocations made from its code show "<unknown module>", so no suppression can name the library they
// came from. With the libraries kept, their globals still count as roots and every report names its
// module (see lsan.supp). This does not hide leaks: our own code is instrumented and named in every
// stack, and a library's real leaks stay visible (and must be suppressed by name, with a reason).
//
// It replaces the sanitizer runtime's dlclose interceptor, which is a weak definition.
extern "C" int dlclose(void*) { return 0; }
