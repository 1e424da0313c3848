// Large buffers and the cost of first touching them. Every page of a new buffer costs a fault
// the first time it is written, and on some virtual machines a fault costs ten microseconds or
// more: 64 MB first touched in 4 KiB pages took 0.8 s on the machine this was measured on, in
// 2 MiB pages 15-20 ms. Buffers the renderer fills at once (the image, the per-vertex and
// per-triangle arrays) are therefore reserved first and advised to use transparent huge pages
// before anything is written to them. The advice is only that: where the kernel has no huge
// pages to give, nothing changes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace baryon {

// Asks for transparent huge pages on the whole 2 MiB pages inside [data, data + bytes).
void advise_huge_pages(const void* data, std::size_t bytes);

// Fresh memory of `bytes` for a buffer that is written before it is read, left uninitialised:
// from 2 MiB up it starts on a 2 MiB boundary and is advised into huge pages whole. A block
// that malloc places anywhere keeps up to 2 MiB at each end in 4 KiB pages, which on the
// machine of the README's measurements took 4-5 ms of faults for a 1080p image's 6 MB against
// 0.5 ms aligned. Throws std::bad_alloc; release with std::free().
void* allocate_for_writing(std::size_t bytes);

struct FreeMemory {
    void operator()(void* p) const { std::free(p); }
};
template <class T>
using WritingBuffer = std::unique_ptr<T[], FreeMemory>;
// n elements from allocate_for_writing(), uninitialised.
template <class T>
WritingBuffer<T> buffer_for_writing(std::size_t n) {
    static_assert(std::is_trivially_default_constructible_v<T> &&
                  std::is_trivially_destructible_v<T>);
    return WritingBuffer<T>(static_cast<T*>(allocate_for_writing(n * sizeof(T))));
}

// std::allocator's interface over allocate_for_writing(): a vector of this allocator keeps its
// elements in whole huge pages once it is 2 MiB or more.
template <class T>
struct PageAllocator {
    using value_type = T;
    PageAllocator() = default;
    template <class U>
    PageAllocator(const PageAllocator<U>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocate_for_writing(n * sizeof(T))); }
    void deallocate(T* p, std::size_t) { std::free(p); }
    template <class U>
    bool operator==(const PageAllocator<U>&) const {
        return true;
    }
};

// v.reserve(n), the new block advised as above before any element is written to it.
template <class T>
void reserve_for_writing(std::vector<T>& v, std::size_t n) {
    if (v.capacity() >= n) return;
    v.reserve(n);
    advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

// v.resize(n) after reserve_for_writing(v, n).
template <class T>
void resize_for_writing(std::vector<T>& v, std::size_t n) {
    reserve_for_writing(v, n);
    v.resize(n);
}

// The memory a render may use when RenderOptions::memory_limit is 0: three quarters of the
// physical memory, or of the control group's limit when that is lower (4 GiB when neither can be
// read). The checks estimate the worst case of every shading mode (flat's lit corners, every
// triangle binned), about twice what an unlit render of 100 M tiny triangles uses; three
// quarters lets that render run on a 24 GiB machine and still leaves the system a quarter.
std::uint64_t default_memory_limit();
// `limit`, or default_memory_limit() when it is 0.
std::uint64_t resolve_memory_limit(std::uint64_t limit);
// "1.5 GiB", "512 MiB", "300 bytes".
std::string format_bytes(std::uint64_t bytes);

}  // namespace baryon
