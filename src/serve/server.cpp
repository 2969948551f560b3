#include "serve/server.h"

#include <fcntl.h>
#include <httplib.h>
#include <malloc.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

#include "serve/credentials.h"
#include "serve/positioned.h"
#include "serve/service.h"
#include "serve/tls.h"

namespace chop::serve {

namespace {

std::atomic<bool> g_stopping{false};
constexpr std::size_t MAX_BODY = 1 << 20;  // 1 MiB
// A stream writes at most this often: the events of a burst go out as one write. Woken
// once per event, 100 streams at 1,000 calls a second took the two cores from the calls.
// Each stream writes in its own slot of the interval (streams joining at once would
// otherwise wake together, 100 threads at a time, and hold the calls up meanwhile).
constexpr auto STREAM_INTERVAL = std::chrono::milliseconds(20);
constexpr int STREAM_SLOTS = 20;
std::atomic<int> g_stream_count{0};

// The first moment after `now` at this stream's phase of the interval: a stream writes
// at most once an interval, at its phase.
std::chrono::steady_clock::time_point next_slot(std::chrono::steady_clock::time_point now, std::chrono::steady_clock::duration phase) {
  const auto since = (now - phase).time_since_epoch();
  return std::chrono::steady_clock::time_point(phase) + (since / STREAM_INTERVAL + 1) * STREAM_INTERVAL;
}

// Holds one of the worker threads' places for an /events stream while the stream lives
// (the stream's provider owns it); released however the stream ends.
class StreamSlot {
public:
  explicit StreamSlot(std::atomic<int>& live) : live_(live) {}
  ~StreamSlot() { --live_; }
  StreamSlot(const StreamSlot&) = delete;
  StreamSlot& operator=(const StreamSlot&) = delete;

private:
  std::atomic<int>& live_;
};

Call to_call(const httplib::Request& req) {
  Call c;
  c.method = req.method;
  c.path = req.path;
  c.body = req.body;
  c.content_type = req.get_header_value("Content-Type");
  c.authorization = req.get_header_value("Authorization");
  c.cookie = req.get_header_value("Cookie");
  c.idempotency_key = req.get_header_value("Idempotency-Key");
  if (req.has_param("token")) c.query_token = req.get_param_value("token");
  for (const auto& [k, v] : req.params) c.query.emplace(k, v);
  return c;
}

void send(const Reply& r, httplib::Response& res) {
  res.status = r.status;
  for (const auto& [k, v] : r.headers) res.set_header(k, v);
  if (r.status != 204 && r.status != 303) res.set_content(r.body, r.content_type);
}

// The server-sent-events stream: the events still in the buffer after the client's
// Last-Event-ID (or ?after=N), then each new one as it happens.
void stream_events(Service& service, const httplib::Request& req, httplib::Response& res, std::shared_ptr<StreamSlot> slot) {
  auto last = std::make_shared<uint64_t>(0);
  auto next_write = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  const std::chrono::steady_clock::duration phase = STREAM_INTERVAL * (g_stream_count++ % STREAM_SLOTS) / STREAM_SLOTS;
  std::string from = req.get_header_value("Last-Event-ID");
  if (from.empty() && req.has_param("after")) from = req.get_param_value("after");
  try {
    if (!from.empty()) *last = std::stoull(from);
  } catch (const std::exception&) {
    *last = 0;
  }
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider("text/event-stream", [&service, last, next_write, phase, slot](std::size_t, httplib::DataSink& sink) {
    std::this_thread::sleep_until(*next_write);
    bool lost = false;
    auto events = service.events_after(*last, 10'000, lost);
    std::string out;
    if (lost) out += "event: lost\ndata: {}\n\n";
    for (const auto& [seq, json] : events) {
      out += "id: " + std::to_string(seq) + "\ndata: " + json + "\n\n";
      *last = seq;
    }
    if (out.empty()) out = ": keep-alive\n\n";
    if (g_stopping) return false;
    *next_write = next_slot(std::chrono::steady_clock::now(), phase);
    return sink.write(out.data(), out.size());
  });
}

}  // namespace

std::string load_or_make_token(const std::string& path) {
  std::ifstream in(path);
  if (in) {
    std::string token;
    std::getline(in, token);
    while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
    if (token.size() < 16) throw std::runtime_error("the token in '" + path + "' is shorter than 16 characters");
    return token;
  }
  std::string token = random_hex(32);
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot create the token file '" + path + "': " + std::strerror(errno));
  std::string line = token + "\n";
  bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ok = ::close(fd) == 0 && ok;
  if (!ok) throw std::runtime_error("cannot write the token file '" + path + "'");
  return token;
}

namespace {

// A positioned error as chop prints them (file:line:col: error: ...), else one line.
void print_error(const Error& e) {
  const Diagnostic& d = e.diagnostic();
  if (d.line > 0) std::fputs(d.rendered.c_str(), stderr);
  else std::fprintf(stderr, "chop serve: error: %s\n", d.message.c_str());
}

// The credentials of --tokens, and --token-file's token as one admin credential (made
// when missing; by default, when neither is given, in $XDG_RUNTIME_DIR or /tmp).
// `token_file` is set to the token file used, if any. Throws chop::Error for a bad
// tokens file, std::runtime_error for the rest.
Credentials load_credentials(const ServerOptions& options, std::string& token_file) {
  Credentials out;
  if (!options.tokens_file.empty()) {
    std::vector<Diagnostic> warnings;
    out = read_tokens_file(options.tokens_file, warnings);
    for (const Diagnostic& w : warnings) std::fputs(w.rendered.c_str(), stderr);
  }
  token_file = options.token_file;
  if (token_file.empty() && options.tokens_file.empty()) {
    const char* dir = std::getenv("XDG_RUNTIME_DIR");
    token_file = std::string(dir && *dir ? dir : "/tmp") + "/chop-serve-" + std::to_string(::getpid()) + ".token";
  }
  if (!token_file.empty()) {
    Credential admin;
    admin.role = Role::ADMIN;
    admin.name = "admin";
    admin.digest = sha256(load_or_make_token(token_file));
    admin.origin = "--token-file " + token_file;
    try {
      out.add(admin);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("the token in '" + token_file + "' is " + e.what());
    }
  }
  if (out.empty())
    throw std::runtime_error("the tokens file '" + options.tokens_file + "' has no credentials, so nobody could call the server: add one with "
                             "'chop serve --new-credential ROLE NAME --tokens " + options.tokens_file + "'");
  return out;
}

}  // namespace

int print_new_credential(const std::string& role_text, const std::string& name, const std::string& tokens_file) {
  std::optional<Role> role = role_named(role_text);
  try {
    if (!role) throw Error(call_error("expected a role (robot, caregiver, viewer or admin), found '" + role_text.substr(0, 40) + "'"));
    if (tokens_file.empty()) throw Error(call_error("--new-credential needs --tokens FILE, the tokens file its line is appended to"));
    NewCredential c = new_credential(*role, name);
    append_credential(tokens_file, c.line);
    std::printf("%s\n", c.token.c_str());
    std::fflush(stdout);
    std::fprintf(stderr, "chop serve: appended '%s' to %s; the token above is shown only now (the file keeps its SHA-256); "
                         "a running server reads the file when it starts\n", c.line.c_str(), tokens_file.c_str());
    return 0;
  } catch (const Error& e) {
    print_error(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chop serve: error: %s\n", e.what());
  }
  return 20;
}

// glibc gives each thread that allocates its own arena (up to 8 per core). The pool's
// threads each handle a few calls and keep what they freed, so the server's RSS crept up
// by about 100 bytes a request over 300,000 requests (bench/serve_bench.sh --only memory)
// while the executive's heap stayed flat (bench/executive_memory). Every call goes through
// one mutex anyway: one arena loses little and keeps the RSS flat (two still crept).
// MALLOC_ARENA_MAX in the environment wins.
namespace {
void limit_malloc_arenas() {
#ifdef M_ARENA_MAX
  if (!std::getenv("MALLOC_ARENA_MAX")) mallopt(M_ARENA_MAX, 1);
#endif
}
}  // namespace

int run_server(Executive& ex, const ExecutiveOptions& exec_options, const ServerOptions& options) {
  limit_malloc_arenas();
  // SIGINT and SIGTERM are taken by one thread that stops the server; the others never
  // see them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  signal(SIGPIPE, SIG_IGN);

  ServiceOptions so;
  std::string token_file;
  std::unique_ptr<httplib::Server> server;
  try {
    so.credentials = load_credentials(options, token_file);
    server = options.tls_cert.empty() ? std::make_unique<httplib::Server>() : make_tls_server(options.tls_cert, options.tls_key);
  } catch (const Error& e) {
    print_error(e);
    return 20;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chop serve: error: %s\n", e.what());
    return 20;
  }
  so.secure_cookie = !options.tls_cert.empty();
  so.journal = options.journal;
  so.lease_min = options.lease_min;
  so.lease_factor = options.lease_factor;
  Service service(ex, so);  // subscribes first, so /events has the arrivals of start()
  try {
    ex.start(exec_options);
    for (const Diagnostic& d : ex.warnings()) std::fputs(d.rendered.c_str(), stderr);
    std::string warning = service.open_journal();
    if (!warning.empty()) std::fprintf(stderr, "%s\n", warning.c_str());
  } catch (const Error& e) {
    std::fprintf(stderr, "%s", e.diagnostic().rendered.c_str());
    return 20;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chop serve: error: %s\n", e.what());
    return 20;
  }
  // Time goes on from the journal's last line: seconds since this process started,
  // after the time the last process recorded.
  const double offset = service.last_journal_time();
  const auto started = std::chrono::steady_clock::now();
  service.set_clock([offset, started] { return offset + std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); });

  httplib::Server& svr = *server;
  const int threads = std::max(20, options.threads);
  svr.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  svr.set_payload_max_length(MAX_BODY);
  svr.set_keep_alive_max_count(100'000);
  svr.set_keep_alive_timeout(5);
  svr.set_tcp_nodelay(true);
  auto answer = [&service](const httplib::Request& req, httplib::Response& res) {
    try {
      send(service.handle(to_call(req)), res);
    } catch (const std::system_error& e) {
      // The journal cannot be written: what was applied is not durable. Stop before
      // anything more is acknowledged; a restart replays what the journal holds.
      std::fprintf(stderr, "chop serve: error: %s; stopping\n", e.what());
      std::fflush(stderr);
      std::_Exit(40);
    }
  };
  // Each live stream holds a worker thread; a quarter of them (at least 16) is kept for
  // the calls, so streams never starve the robot's calls: one too many gets 503.
  const int max_streams = threads - std::max(16, threads / 4);
  std::atomic<int> live_streams{0};
  svr.Get("/events", [&service, &live_streams, max_streams](const httplib::Request& req, httplib::Response& res) {
    if (auto refused = service.refusal(to_call(req), Permission::READ, true)) {
      send(*refused, res);  // 401 or 403
      return;
    }
    if (live_streams.fetch_add(1) >= max_streams) {
      --live_streams;
      res.status = 503;
      res.set_header("Retry-After", "5");
      res.set_content(error_json(call_error("all " + std::to_string(max_streams) + " /events streams are taken (raise --threads)")), "application/json");
      return;
    }
    stream_events(service, req, res, std::make_shared<StreamSlot>(live_streams));
  });
  for (const char* m : {"GET", "POST", "DELETE", "PUT", "PATCH"}) {
    std::string method = m;
    if (method == "GET") svr.Get(".*", answer);
    if (method == "POST") svr.Post(".*", answer);
    if (method == "DELETE") svr.Delete(".*", answer);
    if (method == "PUT") svr.Put(".*", answer);
    if (method == "PATCH") svr.Patch(".*", answer);
  }
  // Errors httplib answers itself (a body over the limit, a request it cannot parse).
  svr.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string message = res.status == 413 ? "the body is larger than 1 MiB"
                          : res.status == 400 ? "the request could not be read (a POST with no body needs 'Content-Length: 0')"
                                              : "the request could not be read (HTTP " + std::to_string(res.status) + ")";
    res.set_content(error_json(call_error(message)), "application/json");
  });

  int port = options.port;
  if (port == 0) {
    port = svr.bind_to_any_port(options.listen);
    if (port < 0) port = 0;
  } else if (!svr.bind_to_port(options.listen, port)) {
    port = 0;
  }
  if (port <= 0) {
    std::fprintf(stderr, "chop serve: error: cannot listen on %s:%d\n", options.listen.c_str(), options.port);
    return 30;
  }
  std::printf("chop serve: listening on %s://%s:%d\n", options.tls_cert.empty() ? "http" : "https", options.listen.c_str(), port);
  if (!token_file.empty()) std::printf("chop serve: token in %s\n", token_file.c_str());
  if (!options.tokens_file.empty()) std::printf("chop serve: credentials from %s\n", options.tokens_file.c_str());
  if (options.tls_cert.empty() && !is_loopback(options.listen))
    std::fprintf(stderr, "chop serve: warning: listening on %s without TLS (--tls-cert, --tls-key): tokens travel in clear, "
                         "anyone on the network can read them and act with them\n", options.listen.c_str());
  if (service.replayed() > 0) std::printf("chop serve: replayed %zu journal lines, time goes on from %.3f\n", service.replayed(), offset);
  std::fflush(stdout);

  std::thread stopper([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    g_stopping = true;
    service.stop_events();
    svr.stop();
  });
  std::thread leases([&] {
    while (!g_stopping) {
      try {
        service.expire_leases();
      } catch (const std::system_error& e) {
        std::fprintf(stderr, "chop serve: error: %s; stopping\n", e.what());
        std::fflush(stderr);
        std::_Exit(40);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "chop serve: error while failing an action whose lease ran out: %s\n", e.what());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  svr.listen_after_bind();
  g_stopping = true;
  pthread_kill(stopper.native_handle(), SIGTERM);  // if the server stopped on its own
  stopper.join();
  leases.join();
  std::printf("chop serve: stopped\n");
  return 0;
}

}  // namespace chop::serve
