// An LD_PRELOAD shim for the power-cut test of `chop serve --journal`
// (tests/serve/power_cut_test.py; docs/serve.md says why a shim).
//
// It stands between the server and the kernel for the system calls that touch the
// journal and the calls that write replies to sockets, and writes a log of them:
//
//   P  a write to the journal: its sequence number, offset and bytes (Z: all zeros)
//   T  the journal cut to a length (ftruncate)
//   B  an fdatasync (or fsync) of the journal begins: every write numbered up to `seq`
//      has returned before it, so it covers them
//   E  that flush returned 0: writes up to `seq` are durable
//   R  a reply begins on a socket, from a thread that wrote journal lines since its last
//      reply: the offset its last line ends at, and whether every line that thread wrote
//      was durable by then (1) or not (0)
//   X  a call on the journal the emulation does not model (writev, mmap, dup, ...)
//
// The test replays the log to know which bytes a power cut at the moment of a SIGKILL
// would keep: the writes covered by a completed flush, and of the others none, a prefix,
// or some. Journal writes are numbered under a lock taken around the write itself, so
// the log's order is the order the writes reached the file, and a flush's B record can
// only cover writes that had returned.
//
// Environment: CHOP_SHIM_JOURNAL (the journal's path), CHOP_SHIM_LOG (the log to append
// to). Without them every call passes straight through.
#include <dlfcn.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

namespace {

#pragma pack(push, 1)
struct Record {
  char type;
  uint32_t tid;
  uint64_t seq;
  uint64_t offset;
  uint64_t length;  // P: bytes that follow; Z: zeros written; R: 1 durable, 0 not
};
#pragma pack(pop)

enum Unsupported : uint64_t { WRITEV = 1, PWRITEV = 2, MMAP = 3, DUP = 4, FALLOCATE = 5, SYNC_FILE_RANGE = 6, WRITE_APPEND = 7 };

template <class F>
F real(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

using open_fn = int (*)(const char*, int, ...);
using openat_fn = int (*)(int, const char*, int, ...);
using close_fn = int (*)(int);
using write_fn = ssize_t (*)(int, const void*, size_t);
using pwrite_fn = ssize_t (*)(int, const void*, size_t, off_t);
using writev_fn = ssize_t (*)(int, const struct iovec*, int);
using pwritev_fn = ssize_t (*)(int, const struct iovec*, int, off_t);
using sync_fn = int (*)(int);
using truncate_fn = int (*)(int, off_t);
using send_fn = ssize_t (*)(int, const void*, size_t, int);
using sendto_fn = ssize_t (*)(int, const void*, size_t, int, const struct sockaddr*, socklen_t);
using sendmsg_fn = ssize_t (*)(int, const struct msghdr*, int);
using mmap_fn = void* (*)(void*, size_t, int, int, int, off_t);
using dup_fn = int (*)(int);
using dup2_fn = int (*)(int, int);
using dup3_fn = int (*)(int, int, int);
using fallocate_fn = int (*)(int, int, off_t, off_t);
using posix_fallocate_fn = int (*)(int, off_t, off_t);
using sync_file_range_fn = int (*)(int, off_t, off_t, unsigned int);

struct Shim {
  bool active = false;
  dev_t journal_dev = 0;
  ino_t journal_ino = 0;
  const char* journal_path = nullptr;
  int log_fd = -1;
  std::mutex journal_mutex;                 // around each journal write and its record
  std::atomic<uint64_t> written_seq{0};     // journal writes numbered so far
  std::atomic<uint64_t> durable_seq{0};     // writes up to here are covered by a completed flush
  std::atomic<uint64_t> sync_ids{0};
  std::vector<char> journal_fds = std::vector<char>(65536, 0);  // fd -> is the journal
  write_fn write = nullptr;

  Shim() {
    write = real<write_fn>("write");
    const char* journal = std::getenv("CHOP_SHIM_JOURNAL");
    const char* log = std::getenv("CHOP_SHIM_LOG");
    if (!journal || !log) return;
    journal_path = journal;
    auto open_real = real<open_fn>("open");
    log_fd = open_real(log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600);
    active = log_fd >= 0;
  }

  bool is_journal(int fd) const { return active && fd >= 0 && static_cast<std::size_t>(fd) < journal_fds.size() && journal_fds[fd]; }

  // After an open: is this descriptor the journal (the same file as the path names)?
  void opened(int fd) {
    if (!active || fd < 0 || static_cast<std::size_t>(fd) >= journal_fds.size()) return;
    struct stat by_fd {}, by_path {};
    if (fstat(fd, &by_fd) != 0 || stat(journal_path, &by_path) != 0) return;
    journal_fds[fd] = by_fd.st_dev == by_path.st_dev && by_fd.st_ino == by_path.st_ino;
  }
  void closed(int fd) {
    if (active && fd >= 0 && static_cast<std::size_t>(fd) < journal_fds.size()) journal_fds[fd] = 0;
  }

  void log(char type, uint64_t seq, uint64_t offset, uint64_t length, const void* data = nullptr, std::size_t size = 0) {
    std::vector<char> buf(sizeof(Record) + size);
    Record r{type, static_cast<uint32_t>(syscall(SYS_gettid)), seq, offset, length};
    std::memcpy(buf.data(), &r, sizeof r);
    if (size) std::memcpy(buf.data() + sizeof r, data, size);
    // One write of the whole record to a file opened O_APPEND: records never interleave.
    for (std::size_t done = 0; done < buf.size();) {
      ssize_t n = write(log_fd, buf.data() + done, buf.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return;
      done += static_cast<std::size_t>(n);
    }
  }
  void unsupported(Unsupported what) { log('X', written_seq.load(), what, 0); }
};

Shim& shim() {
  static Shim s;
  return s;
}

// What this thread wrote to the journal since its last reply.
thread_local uint64_t tl_last_seq = 0;
thread_local uint64_t tl_last_end = 0;
thread_local bool tl_unreplied = false;

bool all_zero(const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  for (std::size_t i = 0; i < n; ++i)
    if (p[i] != '\0') return false;
  return true;
}

// A journal write at `offset`, done by `call` with the lock held; returns its result.
template <class Call>
ssize_t journal_write(const void* data, off_t offset, Call call) {
  Shim& s = shim();
  std::lock_guard<std::mutex> lock(s.journal_mutex);
  const int saved = errno;
  ssize_t n = call();
  const int error = errno;
  if (n > 0) {
    const uint64_t seq = ++s.written_seq;
    const std::size_t size = static_cast<std::size_t>(n);
    if (all_zero(data, size)) s.log('Z', seq, static_cast<uint64_t>(offset), size);
    else s.log('P', seq, static_cast<uint64_t>(offset), size, data, size);
    tl_last_seq = seq;
    tl_last_end = static_cast<uint64_t>(offset) + size;
    tl_unreplied = true;
  }
  errno = n < 0 ? error : saved;
  return n;
}

// Before bytes go to a socket: the first reply after journal writes is checked.
void before_socket_write(int fd) {
  Shim& s = shim();
  if (!s.active || !tl_unreplied) return;
  struct stat st {};
  const int saved = errno;
  if (fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) {
    errno = saved;
    return;
  }
  errno = saved;
  tl_unreplied = false;
  s.log('R', tl_last_seq, tl_last_end, tl_last_seq <= s.durable_seq.load() ? 1 : 0);
}

int journal_sync(int fd, sync_fn call) {
  Shim& s = shim();
  uint64_t covered = 0, id = 0;
  {
    std::lock_guard<std::mutex> lock(s.journal_mutex);
    covered = s.written_seq.load();
    id = ++s.sync_ids;
    s.log('B', covered, id, 0);
  }
  const int rc = call(fd);
  const int error = errno;
  if (rc == 0) {
    std::lock_guard<std::mutex> lock(s.journal_mutex);
    uint64_t d = s.durable_seq.load();
    while (d < covered && !s.durable_seq.compare_exchange_weak(d, covered)) {
    }
    s.log('E', covered, id, 0);
  }
  errno = error;
  return rc;
}

int opened(int fd) {
  shim().opened(fd);
  return fd;
}

}  // namespace

extern "C" {

int open(const char* path, int flags, ...) {
  static auto f = real<open_fn>("open");
  mode_t mode = 0;
  if (flags & (O_CREAT | O_TMPFILE)) {
    va_list ap;
    va_start(ap, flags);
    mode = static_cast<mode_t>(va_arg(ap, int));
    va_end(ap);
  }
  return opened(f(path, flags, mode));
}
int open64(const char* path, int flags, ...) {
  static auto f = real<open_fn>("open64");
  mode_t mode = 0;
  if (flags & (O_CREAT | O_TMPFILE)) {
    va_list ap;
    va_start(ap, flags);
    mode = static_cast<mode_t>(va_arg(ap, int));
    va_end(ap);
  }
  return opened(f(path, flags, mode));
}
int openat(int dir, const char* path, int flags, ...) {
  static auto f = real<openat_fn>("openat");
  mode_t mode = 0;
  if (flags & (O_CREAT | O_TMPFILE)) {
    va_list ap;
    va_start(ap, flags);
    mode = static_cast<mode_t>(va_arg(ap, int));
    va_end(ap);
  }
  return opened(f(dir, path, flags, mode));
}
int openat64(int dir, const char* path, int flags, ...) {
  static auto f = real<openat_fn>("openat64");
  mode_t mode = 0;
  if (flags & (O_CREAT | O_TMPFILE)) {
    va_list ap;
    va_start(ap, flags);
    mode = static_cast<mode_t>(va_arg(ap, int));
    va_end(ap);
  }
  return opened(f(dir, path, flags, mode));
}

int close(int fd) {
  static auto f = real<close_fn>("close");
  shim().closed(fd);
  return f(fd);
}

ssize_t pwrite(int fd, const void* buf, size_t n, off_t offset) {
  static auto f = real<pwrite_fn>("pwrite");
  if (!shim().is_journal(fd)) return f(fd, buf, n, offset);
  return journal_write(buf, offset, [&] { return f(fd, buf, n, offset); });
}
ssize_t pwrite64(int fd, const void* buf, size_t n, off_t offset) {
  static auto f = real<pwrite_fn>("pwrite64");
  if (!shim().is_journal(fd)) return f(fd, buf, n, offset);
  return journal_write(buf, offset, [&] { return f(fd, buf, n, offset); });
}

ssize_t write(int fd, const void* buf, size_t n) {
  static auto f = real<write_fn>("write");
  Shim& s = shim();
  if (s.is_journal(fd)) {
    if (fcntl(fd, F_GETFL) & O_APPEND) s.unsupported(WRITE_APPEND);
    std::lock_guard<std::mutex> lock(s.journal_mutex);  // the offset and the write together
    const off_t at = lseek(fd, 0, SEEK_CUR);
    const int saved = errno;
    ssize_t r = f(fd, buf, n);
    const int error = errno;
    if (r > 0) {
      const uint64_t seq = ++s.written_seq;
      const std::size_t size = static_cast<std::size_t>(r);
      s.log(all_zero(buf, size) ? 'Z' : 'P', seq, static_cast<uint64_t>(at), size, all_zero(buf, size) ? nullptr : buf, all_zero(buf, size) ? 0 : size);
      tl_last_seq = seq;
      tl_last_end = static_cast<uint64_t>(at) + size;
      tl_unreplied = true;
    }
    errno = r < 0 ? error : saved;
    return r;
  }
  before_socket_write(fd);
  return f(fd, buf, n);
}

ssize_t writev(int fd, const struct iovec* iov, int count) {
  static auto f = real<writev_fn>("writev");
  if (shim().is_journal(fd)) shim().unsupported(WRITEV);
  else before_socket_write(fd);
  return f(fd, iov, count);
}
ssize_t pwritev(int fd, const struct iovec* iov, int count, off_t offset) {
  static auto f = real<pwritev_fn>("pwritev");
  if (shim().is_journal(fd)) shim().unsupported(PWRITEV);
  return f(fd, iov, count, offset);
}
ssize_t pwritev64(int fd, const struct iovec* iov, int count, off_t offset) {
  static auto f = real<pwritev_fn>("pwritev64");
  if (shim().is_journal(fd)) shim().unsupported(PWRITEV);
  return f(fd, iov, count, offset);
}

ssize_t send(int fd, const void* buf, size_t n, int flags) {
  static auto f = real<send_fn>("send");
  before_socket_write(fd);
  return f(fd, buf, n, flags);
}
ssize_t sendto(int fd, const void* buf, size_t n, int flags, const struct sockaddr* to, socklen_t len) {
  static auto f = real<sendto_fn>("sendto");
  before_socket_write(fd);
  return f(fd, buf, n, flags, to, len);
}
ssize_t sendmsg(int fd, const struct msghdr* msg, int flags) {
  static auto f = real<sendmsg_fn>("sendmsg");
  before_socket_write(fd);
  return f(fd, msg, flags);
}

int fdatasync(int fd) {
  static auto f = real<sync_fn>("fdatasync");
  if (!shim().is_journal(fd)) return f(fd);
  return journal_sync(fd, f);
}
int fsync(int fd) {
  static auto f = real<sync_fn>("fsync");
  if (!shim().is_journal(fd)) return f(fd);
  return journal_sync(fd, f);
}

int ftruncate(int fd, off_t length) {
  static auto f = real<truncate_fn>("ftruncate");
  Shim& s = shim();
  if (!s.is_journal(fd)) return f(fd, length);
  std::lock_guard<std::mutex> lock(s.journal_mutex);
  const int rc = f(fd, length);
  const int error = errno;
  if (rc == 0) s.log('T', ++s.written_seq, static_cast<uint64_t>(length), 0);
  errno = error;
  return rc;
}
int ftruncate64(int fd, off_t length) { return ftruncate(fd, length); }

void* mmap(void* addr, size_t n, int prot, int flags, int fd, off_t offset) {
  static auto f = real<mmap_fn>("mmap");
  if ((prot & PROT_WRITE) && (flags & MAP_SHARED) && shim().is_journal(fd)) shim().unsupported(MMAP);
  return f(addr, n, prot, flags, fd, offset);
}
void* mmap64(void* addr, size_t n, int prot, int flags, int fd, off_t offset) {
  static auto f = real<mmap_fn>("mmap64");
  if ((prot & PROT_WRITE) && (flags & MAP_SHARED) && shim().is_journal(fd)) shim().unsupported(MMAP);
  return f(addr, n, prot, flags, fd, offset);
}

int dup(int fd) {
  static auto f = real<dup_fn>("dup");
  if (shim().is_journal(fd)) shim().unsupported(DUP);
  return f(fd);
}
int dup2(int fd, int to) {
  static auto f = real<dup2_fn>("dup2");
  if (shim().is_journal(fd)) shim().unsupported(DUP);
  return f(fd, to);
}
int dup3(int fd, int to, int flags) {
  static auto f = real<dup3_fn>("dup3");
  if (shim().is_journal(fd)) shim().unsupported(DUP);
  return f(fd, to, flags);
}

int fallocate(int fd, int mode, off_t offset, off_t length) {
  static auto f = real<fallocate_fn>("fallocate");
  if (shim().is_journal(fd)) shim().unsupported(FALLOCATE);
  return f(fd, mode, offset, length);
}
int posix_fallocate(int fd, off_t offset, off_t length) {
  static auto f = real<posix_fallocate_fn>("posix_fallocate");
  if (shim().is_journal(fd)) shim().unsupported(FALLOCATE);
  return f(fd, offset, length);
}
int sync_file_range(int fd, off_t offset, off_t length, unsigned int flags) {
  static auto f = real<sync_file_range_fn>("sync_file_range");
  if (shim().is_journal(fd)) shim().unsupported(SYNC_FILE_RANGE);
  return f(fd, offset, length, flags);
}

}  // extern "C"
