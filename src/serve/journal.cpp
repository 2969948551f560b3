#include "serve/journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "serve/positioned.h"

namespace chop::serve {

using nlohmann::json;

const char* op_name(Op::Kind k) {
  switch (k) {
    case Op::Kind::SUBMIT: return "submit";
    case Op::Kind::CANCEL: return "cancel";
    case Op::Kind::NEXT: return "next";
    case Op::Kind::DONE: return "done";
    case Op::Kind::FAILED: return "failed";
    case Op::Kind::WORLD: return "world";
  }
  return "?";
}

std::string op_line(const Op& op) {
  json j;
  j["t"] = op.time;
  j["op"] = op_name(op.kind);
  switch (op.kind) {
    case Op::Kind::SUBMIT:
      j["task"] = op.task;
      j["id"] = op.id;
      if (op.deadline >= 0) j["deadline"] = op.deadline;
      break;
    case Op::Kind::CANCEL: j["request"] = op.id; break;
    case Op::Kind::NEXT:
    case Op::Kind::DONE: j["action"] = op.id; break;
    case Op::Kind::FAILED:
      j["action"] = op.id;
      j["add"] = op.change.add;
      j["delete"] = op.change.del;
      j["why"] = op.why;
      break;
    case Op::Kind::WORLD:
      j["add"] = op.change.add;
      j["delete"] = op.change.del;
      break;
  }
  if (!op.robot.empty()) j["robot"] = op.robot;
  if (!op.key.empty()) j["key"] = op.key;
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

namespace {

Op::Kind kind_named(const std::string& name, const std::string& file, const std::string& line) {
  for (Op::Kind k : {Op::Kind::SUBMIT, Op::Kind::CANCEL, Op::Kind::NEXT, Op::Kind::DONE, Op::Kind::FAILED, Op::Kind::WORLD})
    if (name == op_name(k)) return k;
  throw_at(file, line, 0, "unknown journal operation '" + name + "'");
}

std::vector<std::string> strings(const json& j, const char* field, const std::string& file, const std::string& line) {
  std::vector<std::string> out;
  if (!j.contains(field)) return out;
  if (!j[field].is_array()) throw_at(file, line, 0, std::string("'") + field + "' must be an array of atoms");
  for (const auto& s : j[field]) {
    if (!s.is_string()) throw_at(file, line, 0, std::string("'") + field + "' must be an array of atoms");
    out.push_back(s.get<std::string>());
  }
  return out;
}

}  // namespace

Op parse_op_line(const std::string& line, const std::string& file, uint32_t line_no) {
  // Positions count from the line, so the message names the journal's line.
  std::string padded(line_no > 0 ? line_no - 1 : 0, '\n');
  padded += line;
  const std::size_t base = padded.size() - line.size();
  json j;
  try {
    j = json::parse(line);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    std::size_t colon = what.find(": ", what.find("column"));
    throw_at(file, padded, base + (e.byte > 0 ? e.byte - 1 : 0), "malformed journal line: " + (colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  if (!j.is_object() || !j.contains("op") || !j["op"].is_string() || !j.contains("t") || !j["t"].is_number())
    throw_at(file, padded, base, "a journal line is an object with \"t\" (a number) and \"op\" (a string)");
  Op op;
  op.kind = kind_named(j["op"].get<std::string>(), file, padded.substr(0, base) + line);
  op.time = j["t"].get<double>();
  auto number = [&](const char* field) -> uint64_t {
    if (!j.contains(field) || !j[field].is_number_unsigned()) throw_at(file, padded, base, std::string("journal line needs \"") + field + "\", a whole number");
    return j[field].get<uint64_t>();
  };
  switch (op.kind) {
    case Op::Kind::SUBMIT:
      if (!j.contains("task") || !j["task"].is_string()) throw_at(file, padded, base, "journal line needs \"task\", a string");
      op.task = j["task"].get<std::string>();
      op.id = number("id");
      if (j.contains("deadline")) {
        if (!j["deadline"].is_number() || j["deadline"].get<double>() < 0)
          throw_at(file, padded, base, "journal line's \"deadline\" must be a number, 0 or more");
        op.deadline = j["deadline"].get<double>();
      }
      break;
    case Op::Kind::CANCEL: op.id = number("request"); break;
    case Op::Kind::NEXT:
    case Op::Kind::DONE: op.id = number("action"); break;
    case Op::Kind::FAILED:
      op.id = number("action");
      if (j.contains("why") && j["why"].is_string()) op.why = j["why"].get<std::string>();
      [[fallthrough]];
    case Op::Kind::WORLD:
      op.change.add = strings(j, "add", file, padded);
      op.change.del = strings(j, "delete", file, padded);
      break;
  }
  if (j.contains("key") && j["key"].is_string()) op.key = j["key"].get<std::string>();
  if (j.contains("robot")) {
    if (!j["robot"].is_string()) throw_at(file, padded, base, "journal line's \"robot\" must be a string, a robot's name");
    op.robot = j["robot"].get<std::string>();
  }
  return op;
}

JournalContents read_journal(const std::string& path) {
  JournalContents out;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (access(path.c_str(), F_OK) != 0) return out;  // a new journal
    throw_at(path, "", 0, "cannot read the journal");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.resize(std::min(text.size(), text.find('\0')));  // the zeros ahead of the last line
  std::size_t pos = 0;
  uint32_t line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    ++line_no;
    if (end == std::string::npos) {
      out.torn_tail = true;  // written only in part when the server stopped
      break;
    }
    std::string line = text.substr(pos, end - pos);
    if (!line.empty()) {
      out.ops.push_back(parse_op_line(line, path, line_no));
      out.line_numbers.push_back(line_no);
    }
    pos = end + 1;
    out.good_bytes = pos;
  }
  return out;
}

void apply_op(Executive& ex, Op& op) {
  switch (op.kind) {
    case Op::Kind::SUBMIT:
      op.id = ex.submit(op.task, op.time, "request", op.deadline >= 0 ? std::optional<double>(op.deadline) : std::nullopt, op.robot);
      break;
    case Op::Kind::CANCEL: ex.cancel(static_cast<uint32_t>(op.id), op.time); break;
    case Op::Kind::NEXT: {
      std::optional<Action> a = ex.next_action(op.robot, op.time);
      op.id = a ? a->id : 0;
      break;
    }
    case Op::Kind::DONE: ex.done(op.id, op.time); break;
    case Op::Kind::FAILED: ex.failed(op.id, op.change, op.time, op.why); break;
    case Op::Kind::WORLD: ex.update_world(op.change, op.time, "world", op.robot); break;
  }
}

void replay_journal(Executive& ex, const std::string& path, const JournalContents& contents) {
  for (std::size_t i = 0; i < contents.ops.size(); ++i) {
    Op op = contents.ops[i];
    const uint32_t line = contents.line_numbers[i];
    auto mismatch = [&](const std::string& what) {
      Diagnostic d;
      d.severity = "error";
      d.file = path;
      d.line = line;
      d.column = 1;
      d.message = "the journal does not fit this domain and problem: " + what;
      d.rendered = path + ":" + std::to_string(line) + ":1: error: " + d.message + "\n";
      throw Error(d);
    };
    try {
      apply_op(ex, op);
    } catch (const Error& e) {
      mismatch(e.diagnostic().message);
    } catch (const StateError& e) {
      mismatch(e.what());
    }
    if ((op.kind == Op::Kind::SUBMIT || op.kind == Op::Kind::NEXT) && op.id != contents.ops[i].id)
      mismatch(std::string(op_name(op.kind)) + " gave " + std::to_string(op.id) + ", the journal recorded " + std::to_string(contents.ops[i].id));
  }
}

namespace {

// Zeros kept ahead of the last line: a quarter of the journal, from 1 to 64 MiB, so a
// new file costs little and a long run extends it rarely.
uint64_t zeros_ahead(uint64_t written) { return std::clamp<uint64_t>(written / 4, 1 << 20, 64 << 20); }
// The preallocator extends in pieces this large, each flushed on its own, so that no
// call's flush has to carry megabytes of zeros.
constexpr uint64_t ZERO_PIECE = 128 << 10;

}  // namespace

JournalWriter::~JournalWriter() {
  try {
    close();
  } catch (const std::system_error&) {
    // Nothing to tell anyone any more: every acknowledged line was flushed when it was acknowledged.
  }
}

void JournalWriter::fail(const char* what) const {
  throw std::system_error(errno, std::generic_category(), std::string(what) + " the journal '" + path_ + "'");
}

uint64_t JournalWriter::dirty_end(uint64_t from, uint64_t size) const {
  std::vector<char> buf(1 << 16);
  uint64_t end = from;
  for (uint64_t at = from; at < size;) {
    const ssize_t n = ::pread(fd_, buf.data(), static_cast<std::size_t>(std::min<uint64_t>(buf.size(), size - at)), static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot read");
    for (ssize_t i = n; i > 0; --i)
      if (buf[static_cast<std::size_t>(i - 1)] != '\0') {
        end = at + static_cast<uint64_t>(i);
        break;
      }
    at += static_cast<uint64_t>(n);
  }
  return end;
}

void JournalWriter::open(const std::string& path, uint64_t good_bytes) {
  path_ = path;
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (fd_ < 0) fail("cannot open");
  struct stat st {};
  if (::fstat(fd_, &st) != 0) fail("cannot open");
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  // After the last whole line: the zeros an earlier run wrote ahead, which stay, and
  // after a kill the start of lines never acknowledged (a torn tail), which is zeroed
  // so the next line starts on a line of its own and only zeros follow it.
  written_ = good_bytes;
  allocated_ = std::max(size, good_bytes);
  zero_fill(good_bytes, std::max(good_bytes, dirty_end(good_bytes, size)));
  if (allocated_ < good_bytes + zeros_ahead(good_bytes)) zero_fill(allocated_, good_bytes + zeros_ahead(good_bytes));
  if (::fdatasync(fd_) != 0) fail("cannot prepare");
  synced_ = good_bytes;
  preallocator_ = std::thread([this] { preallocate(); });
}

void JournalWriter::zero_fill(uint64_t from, uint64_t to) {
  static const std::vector<char> zeros(1 << 16, '\0');
  for (uint64_t at = from; at < to;) {
    const std::size_t n = static_cast<std::size_t>(std::min<uint64_t>(zeros.size(), to - at));
    const ssize_t put = ::pwrite(fd_, zeros.data(), n, static_cast<off_t>(at));
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) fail("cannot preallocate");
    at += static_cast<uint64_t>(put);
  }
  allocated_ = std::max(allocated_, to);
}

bool JournalWriter::short_of_zeros() const { return allocated_ < written_ + zeros_ahead(written_) / 2; }

void JournalWriter::preallocate() {
  std::unique_lock<std::mutex> lock(write_mutex_);
  while (true) {
    zeros_cv_.wait(lock, [this] { return stopping_ || short_of_zeros(); });
    if (stopping_) return;
    const uint64_t goal = written_ + zeros_ahead(written_);
    while (!stopping_ && allocated_ < goal) {
      try {
        zero_fill(allocated_, std::min(goal, allocated_ + ZERO_PIECE));  // lines wait meanwhile: a copy of 128 KiB
      } catch (const std::system_error&) {
        return;  // lines go on past the zeros, appending; a write that fails stops the server
      }
      lock.unlock();
      // The new length is flushed as the calls' next flush, covering their lines too:
      // one fdatasync at a time, never one beside theirs carrying a length change.
      bool flushed = false;
      {
        std::unique_lock<std::mutex> sync_lock(sync_mutex_);
        synced_cv_.wait(sync_lock, [this] { return !flushing_; });
        flushed = flush(sync_lock);
      }
      lock.lock();
      if (!flushed) return;  // the calls' own flushes report it
    }
  }
}

uint64_t JournalWriter::write(const Op& op) {
  const std::string line = op_line(op) + "\n";
  std::lock_guard<std::mutex> lock(write_mutex_);
  const uint64_t at = written_;
  // Past the zeros (the preallocator fell behind): the line appends, as in a journal
  // without them, and its flush records the new length.
  allocated_ = std::max(allocated_, at + line.size());
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::pwrite(fd_, line.data() + done, line.size() - done, static_cast<off_t>(at + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot write");
    done += static_cast<std::size_t>(n);
  }
  written_ = at + line.size();
  if (short_of_zeros()) zeros_cv_.notify_one();
  return at + line.size();
}

uint64_t JournalWriter::synced() const {
  std::lock_guard<std::mutex> lock(sync_mutex_);
  return synced_;
}

void JournalWriter::sync_through(uint64_t offset) {
  std::unique_lock<std::mutex> lock(sync_mutex_);
  while (fd_ >= 0 && synced_ < offset) {
    if (flushing_) {  // the flush under way may not cover us; the next one will
      synced_cv_.wait(lock);
      continue;
    }
    if (!flush(lock)) fail("cannot flush");
  }
}

bool JournalWriter::flush(std::unique_lock<std::mutex>& sync_lock) {
  flushing_ = true;
  const uint64_t target = written_;  // every line up to here is written whole
  sync_lock.unlock();
  const int rc = ::fdatasync(fd_);
  const int error = errno;
  sync_lock.lock();
  flushing_ = false;
  if (rc == 0) synced_ = std::max(synced_, target);
  synced_cv_.notify_all();
  errno = error;
  return rc == 0;
}

void JournalWriter::close() {
  if (fd_ < 0) return;
  if (preallocator_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(write_mutex_);
      stopping_ = true;
    }
    zeros_cv_.notify_one();
    preallocator_.join();
  }
  sync_through(written_);
  // A journal left by a clean stop is plain JSON lines, without the zeros.
  std::lock_guard<std::mutex> lock(write_mutex_);
  const bool cut = ::ftruncate(fd_, static_cast<off_t>(written_.load())) == 0 && ::fdatasync(fd_) == 0;
  const int error = errno;
  ::close(fd_);
  fd_ = -1;
  if (!cut) {
    errno = error;
    fail("cannot close");
  }
}

}  // namespace chop::serve
