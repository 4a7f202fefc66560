// How a tool's process gets its memory from the kernel (gen_demo_hdr, gl_asset_gen).
//
// A build that touches tens of MB of fresh heap pays a 4 KiB page fault per page, each a few
// microseconds on the team's virtual machines: gen_demo_hdr's 1k -> 256^2 build made ~8500 of them
// (system time ~30% of a fast build's CPU), gl_asset_gen's 2M-triangle grid ~106,000.
// prefer_huge_pages() keeps freed memory in the heap (no trimming, no per-block mmap below 32 MB)
// and asks the kernel for transparent huge pages (2 MiB) for it: gen_demo_hdr's faults ~8500 ->
// ~1100 (CPU ~0.21 -> ~0.12 s), gl_asset_gen's grid ~106,000 -> ~1,600 (CPU about halved; both
// in docs/benchmarks.md).
// Call it once, first thing in main(), before any thread starts. Linux/glibc only (elsewhere a
// no-op); a kernel without THP (or with THP "never") only loses the huge pages.
#pragma once

#include <cstddef>

namespace verve {

struct HugePageHeap {
    // Heap bytes that get the huge-page advice (the first growth of the heap is that large;
    // address space only: nothing is touched until used).
    // 1 GiB: an 8k float equirect (400 MB) in gen_demo_hdr comes from it too, instead of a mapping of
    // its own whose ~100 000 4 KiB first-touch faults cost ~0.6-1 s of CPU (a 1k build touches ~35 MB).
    std::size_t reserve = std::size_t(1) << 30;
    // The first bytes of that growth are left to 4 KiB pages, so that a small run, whose whole
    // heap fits in them, does not hold a 2 MiB page for a few KiB.
    std::size_t small_pages = 0;
};

void prefer_huge_pages(const HugePageHeap& heap = {});

}  // namespace verve
