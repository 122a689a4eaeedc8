#include "alloc_count.hpp"

#include <cstdlib>

namespace {
// initial-exec: in the preloaded shared library a general-dynamic TLS access may go
// through __tls_get_addr, which can itself call malloc (recursion) on a thread's first
// access; a library loaded at startup lives in static TLS, where this model is valid.
__attribute__((tls_model("initial-exec"))) thread_local uint64_t g_allocations = 0;
}  // namespace

uint64_t niw::test::thread_allocations() { return g_allocations; }

extern "C" uint64_t niw_test_thread_allocations(void) { return g_allocations; }

#if defined(NIW_SANITIZED)
// Declared here because GCC ships the sanitizer runtime without its headers.
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, size_t), void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void*, size_t) { ++g_allocations; }
void on_free(const volatile void*) {}
const int g_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace

#else
// glibc exports its allocator under __libc_* names, so these definitions can forward
// to it without dlsym (which itself allocates).
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);

void* malloc(size_t n)
{
    ++g_allocations;
    return __libc_malloc(n);
}
void* calloc(size_t n, size_t m)
{
    ++g_allocations;
    return __libc_calloc(n, m);
}
void* realloc(void* p, size_t n)
{
    ++g_allocations;
    return __libc_realloc(p, n);
}
void* memalign(size_t a, size_t n)
{
    ++g_allocations;
    return __libc_memalign(a, n);
}
void* aligned_alloc(size_t a, size_t n)
{
    ++g_allocations;
    return __libc_memalign(a, n);
}
int posix_memalign(void** out, size_t a, size_t n)
{
    ++g_allocations;
    *out = __libc_memalign(a, n);
    return *out ? 0 : 12 /* ENOMEM */;
}
void free(void* p) { __libc_free(p); }
}
#endif
