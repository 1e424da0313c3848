// The questions asked of the operating system (core/platform.h), checked against what the system
// itself reports, and the default memory budget built from their answers.
#include <doctest/doctest.h>

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/memory.h"
#include "core/platform.h"

using namespace baryon;

namespace {

#if defined(__linux__)
// MemTotal of /proc/meminfo in bytes, the total that sysconf(_SC_PHYS_PAGES) also counts.
std::uint64_t meminfo_total() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kib = 0;
    while (in >> key >> kib) {
        if (key == "MemTotal:") return kib * 1024;
        in.ignore(1 << 10, '\n');
    }
    return 0;
}

// The first cgroup memory limit file that holds a number, read with stdio; 0 when none.
std::uint64_t cgroup_file_limit() {
    for (const char* file :
         {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
        std::FILE* f = std::fopen(file, "r");
        if (!f) continue;
        unsigned long long value = 0;
        const bool number = std::fscanf(f, "%llu", &value) == 1;
        std::fclose(f);
        if (number && value > 0) return value;
    }
    return 0;
}

// Whether the mapping that holds `address` carries the kernel's huge-page advice ("hg" among its
// VmFlags in /proc/self/smaps).
bool huge_pages_advised_at(const void* address) {
    const auto at = reinterpret_cast<std::uintptr_t>(address);
    std::ifstream in("/proc/self/smaps");
    std::string line;
    bool inside = false;
    while (std::getline(in, line)) {
        unsigned long long from = 0, to = 0;
        if (std::sscanf(line.c_str(), "%llx-%llx ", &from, &to) == 2) {
            inside = from <= at && at < to;
        } else if (inside && line.rfind("VmFlags:", 0) == 0) {
            std::istringstream words(line.substr(8));
            std::string word;
            while (words >> word)
                if (word == "hg") return true;
            return false;
        }
    }
    return false;
}

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// Four huge pages of fresh address space, every 4 KiB page marked with its number.
struct Region {
    static constexpr std::size_t kLength = 4 * kHugePage;
    unsigned char* bytes = static_cast<unsigned char*>(
        ::mmap(nullptr, kLength, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
    Region() {
        REQUIRE(bytes != MAP_FAILED);
        for (std::size_t i = 0; i < kLength; i += 4096)
            bytes[i] = static_cast<unsigned char>(i >> 12);
    }
    ~Region() { ::munmap(bytes, kLength); }
    // The first whole huge page inside; it and the next one lie wholly inside the region.
    unsigned char* first_whole_page() const {
        const auto base = reinterpret_cast<std::uintptr_t>(bytes);
        return bytes + (((base + kHugePage - 1) & ~(kHugePage - 1)) - base);
    }
    bool marks_kept() const {
        for (std::size_t i = 0; i < kLength; i += 4096)
            if (bytes[i] != static_cast<unsigned char>(i >> 12)) return false;
        return true;
    }
};
#endif

}  // namespace

#if defined(__linux__)
TEST_CASE("physical memory is the MemTotal the kernel reports") {
    CHECK(physical_memory_bytes() > 0);
    CHECK(physical_memory_bytes() == meminfo_total());
}

TEST_CASE("the cgroup memory limit is the number in the control group's file, or 0") {
    CHECK(cgroup_memory_limit_bytes() == cgroup_file_limit());
}

TEST_CASE("transparent huge pages are advised as madvise advises them, contents kept") {
    // Compared with madvise itself on a second region, because whether the advice shows depends
    // on the kernel and on an emulator between (qemu-user takes the advice without passing it on).
    Region ours, reference;
    advise_transparent_huge_pages(ours.first_whole_page(), 2 * kHugePage);
    REQUIRE(::madvise(reference.first_whole_page(), 2 * kHugePage, MADV_HUGEPAGE) == 0);
    CHECK(huge_pages_advised_at(ours.first_whole_page()) ==
          huge_pages_advised_at(reference.first_whole_page()));
    CHECK_FALSE(huge_pages_advised_at(ours.bytes + Region::kLength - 1));  // past the pages asked
    CHECK(ours.marks_kept());
}
#endif

TEST_CASE("the default memory limit is 3/4 of the physical memory or of a lower cgroup limit") {
    const std::uint64_t memory = physical_memory_bytes(), cgroup = cgroup_memory_limit_bytes();
    std::uint64_t expected = std::uint64_t{4} << 30;  // neither known
    if (memory > 0 || cgroup > 0)
        expected = (memory > 0 && cgroup > 0 ? std::min(memory, cgroup) : memory + cgroup) / 4 * 3;
    CHECK(default_memory_limit() == expected);
    CHECK(resolve_memory_limit(0) == expected);
    CHECK(resolve_memory_limit(12345) == 12345);
}
