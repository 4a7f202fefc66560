// Heap policy of the tools' processes (see process_memory.h).
#include "verve/process_memory.h"

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <limits>
#endif

namespace verve {

void prefer_huge_pages(const HugePageHeap& heap) {
#if defined(__linux__) && defined(__GLIBC__)
    // One arena: TBB's worker threads would otherwise allocate from arenas of their own (mmap'd
    // 64 MB heaps the advice below does not cover). The process allocates a few large buffers per
    // stage, so the arena lock is not contended.
    mallopt(M_ARENA_MAX, 1);
    // Blocks below 32 MB (glibc's largest mmap threshold) come from the heap, and freed memory stays
    // there for the next stage instead of being returned and faulted in again.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    // ... and so do larger ones (an 8k float equirect is 400 MB): a block glibc maps on its own
    // gets no huge-page advice, and its 100 000 4 KiB first-touch faults cost ~0.6 s of CPU.
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
    // Grow the heap once by `reserve` (top pad), then advise huge pages over what it spans: brk
    // growth later would make a new mapping without the advice, hence one large growth up front.
    // While that top lasts, larger blocks come from it too (glibc splits the top chunk before it
    // considers an mmap).
    mallopt(M_TOP_PAD, int(heap.reserve));
    const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
    if (void* p = std::malloc(1 << 20)) std::free(p);
    mallopt(M_TOP_PAD, 64 << 20);
    const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
    constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
    const std::uintptr_t lo = (before + heap.small_pages + kHuge - 1) & ~(kHuge - 1), hi = after & ~(kHuge - 1);
    if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);  // advice only
#else
    (void)heap;
#endif
}

}  // namespace verve
