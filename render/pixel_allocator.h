// patchlight — render: the allocator of an image's pixels (Image::rgba).
//
// Sizing a std::vector<float> writes zeros over all of it, on the thread that sizes it. For a
// render's image that was a serial pass before the tiles start, and the costliest kind: the
// first write to each page, which the kernel must back and zero (a 1920x1080 image is 33 MB;
// in this project's virtual machine that first touch took 2–113 ms for the car's image, in
// five runs). With this allocator a buffer of 1 MB or more comes from mmap as untouched zero
// pages, and a vector's value-initialized elements (resize, the size constructor) are left as
// they are: already zero. The pages are then first touched by the tiles that write them, on
// every thread at once, and pages no tile writes (background) are never backed at all.
//
// Ordinary 4 KB pages, not transparent huge pages (no MADV_HUGEPAGE). A 2 MB page is zeroed
// whole at its first touch, and in a virtual machine that returns free memory to its host (this
// project's does) a huge page that sat free for a few seconds is a fresh host page as well:
// first-touching 33 MB took 44–117 ms with huge pages after 4 s idle, 3–56 ms right after
// another run, against 20–23 ms in 4 KB pages either way (a C loop over one mmap, four rounds).
// In the POV-Ray comparison (bench/povray_compare.py, whose patchlight runs follow 5-s POV-Ray
// runs) that was 42.6× and 38.5× with huge pages against 53.9× and 52.9× without, and a peak
// of 34 MB against 22 MB.
//
// The one difference from std::allocator: a vector that shrinks and grows again gets back the
// values it held, not zeros (the elements are not re-initialized). Size a buffer once, fresh, or
// assign it (assign writes every element).
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace patchlight {

template <class T>
struct PixelAllocator {
  static_assert(std::is_trivially_default_constructible_v<T> && std::is_trivially_destructible_v<T>,
                "PixelAllocator leaves elements uninitialized: trivial types only");
  using value_type = T;
  /// Buffers from this size up are mapped pages of their own, untouched until written.
  static constexpr size_t kMappedBytes = size_t(1) << 20;

  PixelAllocator() = default;
  template <class U>
  constexpr PixelAllocator(const PixelAllocator<U>&) noexcept {}

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
#if defined(__linux__)
    if (bytes >= kMappedBytes) {
      void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      return static_cast<T*>(p);
    }
#endif
    // Small buffers: calloc's zeros, so that every element a vector value-initializes reads 0.
    void* p = std::calloc(n > 0 ? n : 1, sizeof(T));
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }

  void deallocate(T* p, size_t n) noexcept {
#if defined(__linux__)
    if (n * sizeof(T) >= kMappedBytes) {
      munmap(p, n * sizeof(T));
      return;
    }
#endif
    std::free(p);
  }

  /// Value-initialization (no arguments) leaves the element as allocated: zero.
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(static_cast<Args&&>(args)...);
  }

  template <class U>
  bool operator==(const PixelAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace patchlight
