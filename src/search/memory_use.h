// The process's resident memory, read cheaply enough for a search to watch it, and the
// default memory limit of a search: a share of the machine's memory.
#pragma once

#include <cstdint>

namespace chop::search {

// Resident set size in bytes (Linux /proc/self/statm), 0 if it cannot be read.
uint64_t resident_bytes();

// The memory a process may use here: the machine's physical memory, or the cgroup's
// memory.max when that is lower (a container's limit). 0 if neither can be read.
uint64_t available_memory_bytes();

// What `chop plan` allows a search by default: half of available_memory_bytes(), so
// that the planner stops cleanly, with its statistics, long before the kernel's
// out-of-memory killer would stop it (or another process on the same machine).
uint64_t default_memory_limit_bytes();

}  // namespace chop::search
