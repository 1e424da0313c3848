#include "core/memory.h"

#include <sys/mman.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>

namespace baryon {

void advise_huge_pages(const void* data, std::size_t bytes) {
    constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
    const auto begin = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
    const std::uintptr_t last = (begin + bytes) & ~(kHugePage - 1);
    if (last <= first) return;
    // Advice only: a kernel without transparent huge pages refuses it, and nothing is lost.
    (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

namespace {

// A control group's memory limit, from cgroup v2 or v1; 0 when there is none ("max") or none
// can be read.
std::uint64_t cgroup_memory_limit() {
    for (const char* file :
         {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
        std::ifstream in(file);
        unsigned long long value = 0;
        if (in >> value && value > 0) return value;
    }
    return 0;
}

std::uint64_t find_default_memory_limit() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGE_SIZE);
    std::uint64_t memory = pages > 0 && page_size > 0 ? std::uint64_t(pages) * page_size : 0;
    const std::uint64_t cgroup = cgroup_memory_limit();
    if (cgroup > 0 && (memory == 0 || cgroup < memory)) memory = cgroup;
    return memory > 0 ? memory / 2 : std::uint64_t{4} << 30;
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
