// How the gen_demo_hdr processes (the tool, the bench) get their memory from the kernel.
//
// A 1k environment -> 256^2 build touches ~35 MB of fresh heap (the image, the source cube and its
// mips, every level, its RGBA16F texels, the file): ~8500 4 KiB page faults, each a few
// microseconds on the team's virtual machines, which made the system time ~30% of the CPU time of
// a fast build. prefer_huge_pages() keeps freed memory in the heap (no trimming, no per-block
// mmap below 32 MB) and asks the kernel for transparent huge pages (2 MiB) for it, which takes
// the faults to ~1100 and the fast build's CPU from ~0.21 s to ~0.12 s (docs/benchmarks.md).
// Larger blocks come from the same heap too (no mmap at all): an 8k float equirect (400 MB) mapped
// on its own took ~100 000 faults of 4 KiB, ~0.6-1 s of CPU in both modes; hence the 1 GiB of
// advised heap (address space; a 1k build still touches ~35 MB).
// Call it once, first thing in main(), before any thread starts. Linux/glibc only (elsewhere a
// no-op); a kernel without THP (or with THP "never") only loses the huge pages.
#pragma once

#include <cstddef>

namespace verve::ibl {

// `reserve` bytes of heap get the huge-page advice (the first growth of the heap is that large;
// address space only: nothing is touched until used).
void prefer_huge_pages(std::size_t reserve = std::size_t(1) << 30);

}  // namespace verve::ibl
