// The float storage of images and cube maps: a std::vector whose elements may be left
// uninitialised when a stage writes every one of them anyway.
//
// std::vector<float>(n) zero-fills: for buffers a stage then overwrites entirely (the decoded
// image, the resampled cube, every mip and prefiltered level) that is a serial memset in the
// process's critical path plus the first-touch page faults, paid before the parallel pass that
// would have touched the pages anyway (a 1k -> 256^2 build zero-filled ~40 MB, ~24 M instructions
// on the main thread; an 8k float equirect 400 MB). Image(w, h) and CubeMap(n) still zero-fill;
// only the constructors taking kUninitialised skip it, and only where every element is written.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace verve::ibl {

// std::allocator, except that value-initialisation (vector(n), resize(n)) default-initialises:
// no zeroing of trivial types. Explicit values (vector(n, 0.0f), {1, 2, 3}) are unchanged.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() noexcept = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

using FloatBuffer = std::vector<float, DefaultInitAllocator<float>>;

// Tag of the constructors that leave the texels uninitialised: the caller writes every one.
struct Uninitialised {};
inline constexpr Uninitialised kUninitialised{};

}  // namespace verve::ibl
