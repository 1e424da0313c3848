#include "core/memory.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "core/platform.h"

namespace baryon {

void advise_huge_pages(const void* data, std::size_t bytes) {
    constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
    const auto begin = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t last = (begin + bytes) & ~(kHugePage - 1);
    if (last <= first) return;
    advise_transparent_huge_pages(reinterpret_cast<void*>(first), last - first);
}

void* allocate_for_writing(std::size_t bytes) {
    constexpr std::size_t kHugePage = std::size_t{2} << 20;
    void* p = nullptr;
    if (bytes < kHugePage) {
        p = std::malloc(bytes > 0 ? bytes : 1);
    } else {
        const std::size_t whole = (bytes + kHugePage - 1) & ~(kHugePage - 1);
        if (whole >= bytes) p = std::aligned_alloc(kHugePage, whole);
        if (p) advise_transparent_huge_pages(p, whole);
    }
    if (!p) throw std::bad_alloc();
    return p;
}

namespace {

std::uint64_t find_default_memory_limit() {
    std::uint64_t memory = physical_memory_bytes();
    const std::uint64_t cgroup = cgroup_memory_limit_bytes();
    if (cgroup > 0 && (memory == 0 || cgroup < memory)) memory = cgroup;
    return memory > 0 ? memory / 4 * 3 : std::uint64_t{4} << 30;
}

}  // namespace

std::uint64_t default_memory_limit() {
    // The machine's memory does not change while the process runs: read once.
    static const std::uint64_t limit = find_default_memory_limit();
    return limit;
}

std::uint64_t resolve_memory_limit(std::uint64_t limit) {
    return limit > 0 ? limit : default_memory_limit();
}

std::string format_bytes(std::uint64_t bytes) {
    const char* const units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    if (bytes < 1024) return std::to_string(bytes) + " bytes";
    double value = double(bytes);
    int unit = -1;
    while (value >= 1024.0 && unit < 5) {
        value /= 1024.0;
        ++unit;
    }
    char text[64];
    std::snprintf(text, sizeof text, "%.3g %s", value, units[unit]);
    return text;
}

}  // namespace baryon
