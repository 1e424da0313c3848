#include "core/platform.h"

#if defined(__linux__)
#include <sched.h>
#include <sys/mman.h>

#include <fstream>
#endif
#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

#include <algorithm>
#include <thread>

namespace baryon {

void advise_transparent_huge_pages(void* begin, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // Advice only: a kernel without transparent huge pages refuses it, and nothing is lost.
    (void)::madvise(begin, bytes, MADV_HUGEPAGE);
#else
    (void)begin;
    (void)bytes;
#endif
}

std::uint64_t physical_memory_bytes() {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
    const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page_size > 0 ? std::uint64_t(pages) * std::uint64_t(page_size) : 0;
#else
    return 0;
#endif
}

std::uint64_t cgroup_memory_limit_bytes() {
#if defined(__linux__)
    for (const char* file :
         {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
        std::ifstream in(file);
        unsigned long long value = 0;
        if (in >> value && value > 0) return value;
    }
#endif
    return 0;
}

unsigned available_cpus() {
#if defined(__linux__)
    cpu_set_t mask;
    CPU_ZERO(&mask);
    if (::sched_getaffinity(0, sizeof mask, &mask) == 0 && CPU_COUNT(&mask) > 0)
        return unsigned(CPU_COUNT(&mask));
#endif
    return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace baryon
