/* [alloccount]: a test-only Pd object (never installed) that reads the heap-allocation
 * counter of tests/support/alloc_count.cpp, preloaded into pd as
 * build/tests/libniw_alloccount.so by tests/run for tests/pd/alloc-*.pd.
 * bang -> the allocations made by the calling thread (Pd's main thread) since this
 * object was created; -1, with an error, when the counter is not preloaded, so that a
 * test fails instead of passing on a count that can never change. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdint.h>

#include <m_pd.h>

typedef uint64_t (*t_counter)(void);

typedef struct _alloccount {
    t_object x_obj;
    t_counter x_count;
    /* Counted from creation: Pd floats hold integers exactly only up to 2^24, and
     * pd's own start-up may already have made many allocations. */
    uint64_t x_start;
} t_alloccount;

static t_class *alloccount_class;

static void alloccount_bang(t_alloccount *x)
{
    if (!x->x_count) {
        pd_error(x, "alloccount: no allocation counter: run pd with "
                    "LD_PRELOAD=build/tests/libniw_alloccount.so (tests/run does, for alloc-*.pd)");
        outlet_float(x->x_obj.ob_outlet, -1);
        return;
    }
    outlet_float(x->x_obj.ob_outlet, (t_float)(x->x_count() - x->x_start));
}

static void *alloccount_new(void)
{
    t_alloccount *x = (t_alloccount *)pd_new(alloccount_class);
    outlet_new(&x->x_obj, &s_float);
    /* Looked up here, not on bang: dlsym may allocate (its error string). */
    x->x_count = (t_counter)dlsym(RTLD_DEFAULT, "niw_test_thread_allocations");
    if (x->x_count)
        x->x_start = x->x_count();
    else
        pd_error(x, "alloccount: niw_test_thread_allocations not found (libniw_alloccount.so "
                    "not preloaded); every bang outputs -1");
    return x;
}

void alloccount_setup(void)
{
    alloccount_class = class_new(gensym("alloccount"), (t_newmethod)alloccount_new, 0,
                                 sizeof(t_alloccount), CLASS_DEFAULT, A_NULL);
    class_addbang(alloccount_class, alloccount_bang);
}
