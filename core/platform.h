// What Baryon asks of the operating system beyond standard C++: one function per question, each
// with an answer on every system. Where a call is Linux's alone (madvise's huge-page advice, the
// cgroup files), the function elsewhere does nothing or answers 0 for "unknown", which its
// callers already take as "no advice" or "no limit known".
#pragma once

#include <cstddef>
#include <cstdint>

namespace baryon {

// Advises the kernel to back [begin, begin + bytes), which must start and end on 2 MiB
// boundaries, with transparent huge pages. Linux (madvise MADV_HUGEPAGE); nothing elsewhere.
void advise_transparent_huge_pages(void* begin, std::size_t bytes);

// The machine's physical memory in bytes (sysconf on POSIX systems that report it); 0 when
// unknown.
std::uint64_t physical_memory_bytes();

// The memory limit of this process's control group in bytes (cgroup v2, then v1); 0 when there
// is none ("max"), none can be read, or the system is not Linux.
std::uint64_t cgroup_memory_limit_bytes();

// How many CPUs this process may run on: its affinity mask on Linux (what Slurm's
// --cpus-per-task, taskset or numactl allot it; a CPU quota such as a Kubernetes limit is not a
// mask and is not seen), else the machine's hardware threads. At least 1.
unsigned available_cpus();

}  // namespace baryon
