// The journal of `chop serve`: one JSON line per accepted call that changed the
// executive, with the time it happened at, appended and flushed to disk (fdatasync)
// before the reply is sent. Replaying the lines, in order and at their times, into an
// executive loaded with the same domain, problem, priorities and durations rebuilds the
// state the server had: the executive's decisions depend only on the calls and their
// times.
//
//   {"t":12.5,"op":"submit","task":"(send_water person1)","id":3,"key":"k17"}
//   {"t":12.6,"op":"next","action":8}          an action given out (0: none, but the
//                                               call replanned and so changed the log)
//   {"t":19.0,"op":"done","action":8}
//   {"t":19.1,"op":"failed","action":9,"add":["(blocked kitchen)"],"delete":[],"why":"..."}
//   {"t":20.0,"op":"cancel","request":3}
//   {"t":21.0,"op":"world","add":[],"delete":["(blocked kitchen)"]}
//
// With several robots, "robot" names the robot a line is about: the one a "next" asked
// for, the one whose action a "done" or "failed" reported (for the reader: the action's
// id says it), the one a "submit" was pinned to, the one whose sensors a "world" came
// from. Lines of a problem without robots have no "robot".
//
// `key` is the caller's Idempotency-Key, when it gave one: a retried call with the same
// key is answered without being applied again, also after a restart.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "chop/executive.h"

namespace chop::serve {

struct Op {
  enum class Kind { SUBMIT, CANCEL, NEXT, DONE, FAILED, WORLD };
  Kind kind = Kind::SUBMIT;
  double time = 0;
  std::string task;     // SUBMIT: the task as the caller wrote it
  double deadline = -1; // SUBMIT: when it should be done by, on the executive's clock; -1: none
  double within = -1;   // SUBMIT, as the caller gave it: the deadline is the arrival + within (not journaled)
  uint64_t id = 0;      // SUBMIT: request id given; CANCEL: the request; NEXT: the action
                        // given (0: none); DONE, FAILED: the action
  WorldChange change;   // FAILED, WORLD
  std::string why;      // FAILED
  std::string key;      // the caller's Idempotency-Key, or empty
  std::string robot;    // NEXT: the robot asked for; DONE, FAILED: the action's; SUBMIT: the
                        // robot it is pinned to; WORLD: whose sensors saw it; empty: none
};

const char* op_name(Op::Kind k);  // "submit", "cancel", ...

// One line of JSON, without the newline.
std::string op_line(const Op& op);
// Reads one line; throws chop::Error positioned at `file:line_no`.
Op parse_op_line(const std::string& line, const std::string& file, uint32_t line_no);

struct JournalContents {
  std::vector<Op> ops;
  std::vector<uint32_t> line_numbers;  // of each op, for messages
  uint64_t good_bytes = 0;             // the length up to the end of the last whole line
  bool torn_tail = false;              // the last line had no newline: a write cut short
};
// Reads a journal; a missing file is an empty journal. The lines end at the first zero
// byte: a running server keeps zeros written ahead of its last line (see JournalWriter),
// and a server that was killed leaves them. A torn last line is left out (torn_tail);
// any other bad line throws chop::Error with its line number.
JournalContents read_journal(const std::string& path);

// Applies one op to the executive at its time, as the live server does. For SUBMIT and
// NEXT, fills op.id with what the executive gave (a replay checks it against the
// journal). Throws chop::Error or chop::StateError as the executive does.
void apply_op(Executive& ex, Op& op);

// Replays `contents` into `ex`; a line whose outcome differs from the recorded one (a
// journal of another domain or problem) throws chop::Error naming the line.
void replay_journal(Executive& ex, const std::string& path, const JournalContents& contents);

// Appends lines to a journal file, each written whole, and makes them durable with
// fdatasync. Writing and flushing are apart so that calls answered together share one
// flush (group commit): a call writes its line under the executive's mutex, in order,
// then waits, without that mutex, until a flush covers it. One waiter at a time flushes
// everything written so far; those that wrote meanwhile wait for the next flush.
//
// The file is kept filled with zero bytes ahead of the last line (preallocated, by a
// thread of its own in small flushed pieces), and lines overwrite the zeros: a flush then
// has only data to write, not the file's new length, so it does not wait for a commit of
// the file system's journal (and the other programs' writes it carries). A clean close
// cuts the zeros off again.
class JournalWriter {
public:
  JournalWriter() = default;
  ~JournalWriter();  // close()s, ignoring errors
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;
  // Opens (creating with mode 0600), zeroes what follows `good_bytes` (a torn tail),
  // preallocates and starts the preallocator. Throws std::system_error.
  void open(const std::string& path, uint64_t good_bytes);
  bool is_open() const { return fd_ >= 0; }
  // Writes the line (not yet durable); returns the journal's length after it. Callers
  // write one at a time (under the executive's mutex). Throws std::system_error.
  uint64_t write(const Op& op);
  // Returns once every byte up to `offset` is on disk. Throws std::system_error.
  void sync_through(uint64_t offset);
  uint64_t written() const { return written_; }
  uint64_t synced() const;
  // write() and sync_through() at once.
  void append(const Op& op) { sync_through(write(op)); }
  // Flushes, cuts the preallocated zeros off and closes. Throws std::system_error.
  void close();

private:
  void zero_fill(uint64_t from, uint64_t to);   // under write_mutex_; throws std::system_error
  uint64_t dirty_end(uint64_t from, uint64_t size) const;  // after the last non-zero byte
  bool short_of_zeros() const;                  // under write_mutex_
  void preallocate();                           // the preallocator thread
  // One fdatasync of everything written, as the one flush under way; false on error
  // (errno set). Called with sync_mutex_ held and flushing_ false.
  bool flush(std::unique_lock<std::mutex>& sync_lock);
  void fail(const char* what) const;            // throws std::system_error from errno

  int fd_ = -1;
  std::string path_;
  std::atomic<uint64_t> written_{0};
  uint64_t allocated_ = 0;   // the file's length: zeros from written_ up to here; under write_mutex_
  bool stopping_ = false;    // under write_mutex_
  std::condition_variable zeros_cv_;
  std::thread preallocator_;
  uint64_t synced_ = 0;      // under sync_mutex_
  bool flushing_ = false;    // a waiter is in fdatasync; under sync_mutex_
  std::mutex write_mutex_;
  mutable std::mutex sync_mutex_;
  std::condition_variable synced_cv_;
};

}  // namespace chop::serve
