#include "search/memory_use.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace chop::search {

uint64_t resident_bytes() {
  // The file stays open: one pread per reading, no open/close, as a search reads it
  // every few milliseconds.
  static const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[128];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return 0;
  buf[n] = '\0';
  // "size resident shared ...", in pages.
  char* end = nullptr;
  std::strtoull(buf, &end, 10);
  const unsigned long long pages = std::strtoull(end, nullptr, 10);
  static const long page = ::sysconf(_SC_PAGESIZE);
  return static_cast<uint64_t>(pages) * static_cast<uint64_t>(page > 0 ? page : 4096);
}

namespace {

uint64_t physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<uint64_t>(pages) * static_cast<uint64_t>(page) : 0;
}

uint64_t read_limit(const std::string& path) {
  std::ifstream in(path);
  std::string value;
  if (!(in >> value) || value == "max") return 0;
  return std::strtoull(value.c_str(), nullptr, 10);
}

// The lowest memory limit of this process's control groups (v2 memory.max, v1
// memory.limit_in_bytes, each at the group's path and at the mount's root, which is
// the group itself inside a container); 0 when there is none.
uint64_t cgroup_limit() {
  std::ifstream self("/proc/self/cgroup");
  std::string line, v2 = "/", v1 = "/";
  while (std::getline(self, line)) {
    if (line.rfind("0::", 0) == 0) v2 = line.substr(3);
    const auto memory = line.find(":memory:");
    if (memory != std::string::npos) v1 = line.substr(memory + 8);
  }
  uint64_t lowest = 0;
  for (const std::string& path : {"/sys/fs/cgroup" + v2 + "/memory.max", std::string("/sys/fs/cgroup/memory.max"),
                                  "/sys/fs/cgroup/memory" + v1 + "/memory.limit_in_bytes", std::string("/sys/fs/cgroup/memory/memory.limit_in_bytes")}) {
    const uint64_t limit = read_limit(path);
    if (limit != 0 && (lowest == 0 || limit < lowest)) lowest = limit;
  }
  return lowest;
}

}  // namespace

uint64_t available_memory_bytes() {
  const uint64_t physical = physical_memory(), group = cgroup_limit();
  if (physical == 0) return group;
  return group != 0 && group < physical ? group : physical;
}

uint64_t default_memory_limit_bytes() { return available_memory_bytes() / 2; }

}  // namespace chop::search
