// The HTTP API of `chop serve`, apart from the network: a call (method, path, headers,
// body) goes in, a reply (status, JSON body) comes out. It decodes and checks the call,
// authenticates it, applies it to the public executive under one mutex, journals what
// changed the executive before replying, and keeps the recent events for /events. No
// planning happens here: every decision is the executive's.
//
// The contract is docs/serve-api.yaml; docs/serve.md explains the choices.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "chop/executive.h"
#include "serve/access.h"
#include "serve/credentials.h"
#include "serve/journal.h"

namespace chop::serve {

struct ServiceOptions {
  Credentials credentials;           // who may call (every route but GET /health needs one)
  bool secure_cookie = false;        // served over HTTPS: the page's cookie is sent over HTTPS only
  std::string journal;               // empty: no journal
  double lease_min = 30;             // an action's lease: max(lease_min, lease_factor * duration)
  double lease_factor = 3;
  std::size_t event_buffer = 4096;   // events kept for /events clients that join or lag
  std::size_t idempotency_keys = 16384;  // replies remembered for retried calls
};

struct Call {
  std::string method;  // GET, POST, DELETE, ...
  std::string path;    // without the query
  std::string body;
  std::string content_type;
  std::string authorization;    // the Authorization header
  std::string cookie;           // the Cookie header
  std::string query_token;      // ?token=..., accepted for GET / and GET /events only
  std::map<std::string, std::string> query;  // the query's parameters (?end=14 for /axis)
  std::string idempotency_key;  // the Idempotency-Key header
};

struct Reply {
  int status = 200;
  std::string body;  // JSON, or the page's HTML
  std::string content_type = "application/json";
  std::vector<std::pair<std::string, std::string>> headers;
};

class Service {
public:
  // `ex` must be started. `clock` gives the time of a live call (seconds); it is asked
  // after the journal is replayed, and must not go below `last_journal_time()`.
  Service(Executive& ex, ServiceOptions options);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Replays the journal (if the options name one) and opens it for appending. Throws
  // chop::Error for a bad journal. Returns a warning for a torn last line, or "".
  std::string open_journal();
  double last_journal_time() const { return last_time_; }
  std::size_t replayed() const { return replayed_; }

  void set_clock(std::function<double()> clock) { clock_ = std::move(clock); }

  // Answers one call. Never throws for bad input; a journal that cannot be written
  // makes it throw std::system_error (the caller stops: the state is no longer durable).
  Reply handle(const Call& call);
  // The credential a call presents (its bearer token, else the page's cookie, else
  // ?token= when `allow_query_token`), or nullptr for none or an unknown token.
  const Credential* credential_of(const Call& call, bool allow_query_token) const;
  // The reply refusing a call that needs `p`: 401 without a known credential, 403 when
  // its role lacks `p`; nullopt when the call may go on. (The server asks it for
  // GET /events, which it streams itself.)
  std::optional<Reply> refusal(const Call& call, Permission p, bool allow_query_token) const;

  // Fails the running action when its lease has run out (journaled). Returns the time
  // its lease ends, if one is running.
  std::optional<double> expire_leases();

  // Events after `seq`, as SSE-ready JSON; waits up to `wait_ms` for one to come.
  // `lost` is set when events after `seq` have left the buffer.
  std::vector<std::pair<uint64_t, std::string>> events_after(uint64_t seq, int wait_ms, bool& lost);
  void stop_events();  // wakes every waiting stream, for shutdown

private:
  Reply route(const Call& call);
  Reply page(const Call& call) const;
  Reply me(const Credential& who) const;
  Reply axis(const Call& call) const;
  Reply submit(const Call& call);
  Reply cancel(uint32_t id, const Call& call);
  Reply next_action();
  Reply report(uint64_t action, bool ok, const Call& call);
  Reply world(const Call& call);
  Reply list_requests() const;
  Reply get_request(uint32_t id) const;
  Reply plan() const;
  Reply schedule() const;
  Reply health() const;
  Reply task_kinds() const;
  // Applies `op` now, journals it, and remembers the reply under its key.
  void commit(Op& op);
  double now();
  std::optional<Reply> replayed_reply(const std::string& key) const;
  void remember(const std::string& key, const Reply& reply);
  Reply reply_for(const Op& op) const;  // what a call answered, rebuilt from its op

  Executive& ex_;
  ServiceOptions options_;
  std::function<double()> clock_;
  mutable std::mutex mutex_;  // the executive is not thread-safe
  JournalWriter journal_;
  double last_time_ = 0;
  std::size_t replayed_ = 0;
  uint64_t events_seen_ = 0;
  // Replies by idempotency key, oldest first out.
  std::unordered_map<std::string, Reply> replies_;
  std::deque<std::string> reply_order_;

  std::mutex events_mutex_;
  std::condition_variable events_cv_;
  std::deque<std::pair<uint64_t, std::string>> events_;
  bool events_stopped_ = false;
  uint64_t subscription_ = 0;
};

// JSON of the public types, as the API gives them.
std::string action_json(const Action& a, double lease_end);
std::string error_json(const Diagnostic& d);

}  // namespace chop::serve
