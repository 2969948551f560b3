// Load on `chop serve` over the loopback (bench/serve_bench.sh starts the server):
//  1. POST /requests latency, 16 clients together sending 1,000 requests/s (paced);
//  2. the time from an action's done to the next action, with 50 open requests;
//  3. 1. again while 100 /events streams are open and read;
//  4. the server's memory (VmRSS) as 100,000 requests are submitted and run to done, at
//     every tenth of them, with the server's totals (requests, retired, done);
//  and, with --flush-probe DIR, first the disk's own cost: one fdatasync of one line in a
//  file like the journal (preallocated), which every acknowledged call waits for; with
//  --ca FILE, every call goes over HTTPS, the server's certificate checked against FILE;
//  5. POST /requests from one client, one new connection each (over HTTPS, a TLS
//     handshake each).
// Every loop is bounded in count and time; only 127.0.0.1 is used.
//   serve_bench PORT TOKEN_FILE SERVER_PID [--requests N] [--rate R] [--memory-requests N] [--only memory] [--flush-probe DIR] [--ca FILE]
#include <fcntl.h>
#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Setup {
  int port = 0;
  std::string token;
  int pid = 0;
  std::string ca;  // HTTPS, with this CA file; empty: HTTP
};

// A client of the server, over HTTPS when the setup has a CA file (the certificate is
// checked against it, never waved through).
httplib::Client client(const Setup& s) {
  httplib::Client cli((s.ca.empty() ? "http://127.0.0.1:" : "https://127.0.0.1:") + std::to_string(s.port));
  if (!s.ca.empty()) {
    cli.set_ca_cert_path(s.ca.c_str());
    cli.enable_server_certificate_verification(true);
  }
  return cli;
}

httplib::Headers auth(const Setup& s) { return {{"Authorization", "Bearer " + s.token}}; }

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

long rss_kib(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

// fdatasync after each of `lines` lines written over zeros in DIR/flush-probe: the least
// a journaled call can cost.
void flush_probe(const std::string& dir, int lines) {
  const std::string path = dir + "/flush-probe";
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    std::perror(path.c_str());
    return;
  }
  const std::string zeros(1 << 20, '\0');
  const std::string line = std::string(110, 'x') + "\n";
  bool ok = ::write(fd, zeros.data(), zeros.size()) == static_cast<ssize_t>(zeros.size()) && ::fdatasync(fd) == 0;
  std::vector<double> lat;
  for (int i = 0; ok && i < lines; ++i) {
    ok = ::pwrite(fd, line.data(), line.size(), static_cast<off_t>(i * line.size())) == static_cast<ssize_t>(line.size());
    auto t = Clock::now();
    ok = ok && ::fdatasync(fd) == 0;
    lat.push_back(ms_since(t));
  }
  ::close(fd);
  ::unlink(path.c_str());
  if (!ok) std::perror("flush probe");
  std::printf("fdatasync of one line (the disk alone), %zu samples: p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", lat.size(), percentile(lat, 0.5),
              percentile(lat, 0.99), percentile(lat, 1.0));
}

const char* const TASKS[] = {"(open_tv tv)", "(send_water person1)"};

// 16 clients, each sending its share of `rate` requests/s for `count` requests in all.
std::vector<double> submit_load(const Setup& s, int clients, int count, double rate, int& errors) {
  std::vector<std::vector<double>> lat(static_cast<std::size_t>(clients));
  std::atomic<int> errs{0};
  std::vector<std::thread> threads;
  const auto start = Clock::now();
  for (int c = 0; c < clients; ++c)
    threads.emplace_back([&, c] {
      httplib::Client cli = client(s);
      cli.set_keep_alive(true);
      cli.set_tcp_nodelay(true);  // headers and body go out at once, not 40 ms apart
      const int mine = count / clients;
      const double interval = static_cast<double>(clients) / rate;  // seconds between my requests
      for (int i = 0; i < mine; ++i) {
        auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((i + static_cast<double>(c) / clients) * interval));
        std::this_thread::sleep_until(due);
        auto t = Clock::now();
        std::string body = std::string("{\"task\": \"") + TASKS[(i + c) % 2] + "\"}";
        auto r = cli.Post("/requests", auth(s), body, "application/json");
        lat[static_cast<std::size_t>(c)].push_back(ms_since(t));
        if (!r || r->status != 201) ++errs;
      }
    });
  for (auto& t : threads) t.join();
  errors = errs;
  std::vector<double> all;
  for (auto& v : lat) all.insert(all.end(), v.begin(), v.end());
  return all;
}

// Claims and finishes actions until the robot is idle (bounded).
int drain(httplib::Client& cli, const Setup& s, int limit) {
  int n = 0;
  for (; n < limit; ++n) {
    auto a = cli.Post("/actions/next", auth(s), "", "application/json");
    if (!a || a->status != 200) break;
    auto id = a->body.substr(a->body.find("\"id\":") + 5);
    cli.Post("/actions/" + id.substr(0, id.find_first_of(",}")) + "/done", auth(s), "", "application/json");
  }
  return n;
}

void done_to_next(const Setup& s, int open, int rounds) {
  httplib::Client cli = client(s);
  cli.set_keep_alive(true);
  cli.set_tcp_nodelay(true);
  drain(cli, s, 1'000'000);
  for (int i = 0; i < open; ++i) cli.Post("/requests", auth(s), std::string("{\"task\": \"") + TASKS[i % 2] + "\"}", "application/json");
  std::vector<double> lat;
  auto a = cli.Post("/actions/next", auth(s), "", "application/json");
  for (int i = 0; i < rounds && a; ++i) {
    if (a->status != 200) {  // every open request finished: more
      for (int j = 0; j < open; ++j) cli.Post("/requests", auth(s), std::string("{\"task\": \"") + TASKS[j % 2] + "\"}", "application/json");
      a = cli.Post("/actions/next", auth(s), "", "application/json");
      continue;
    }
    auto id = a->body.substr(a->body.find("\"id\":") + 5);
    id = id.substr(0, id.find_first_of(",}"));
    cli.Post("/actions/" + id + "/done", auth(s), "", "application/json");
    auto t = Clock::now();
    a = cli.Post("/actions/next", auth(s), "", "application/json");
    lat.push_back(ms_since(t));
  }
  auto sched = cli.Get("/schedule", auth(s));
  std::string unfinished = sched ? sched->body.substr(sched->body.find("\"unfinished\":") + 13, 6) : "?";
  std::printf("(open requests at the end: %s)\n", unfinished.substr(0, unfinished.find_first_of(",}")).c_str());
  std::printf("done -> next action, %d open requests: %zu samples, p50 %.3f ms, p99 %.3f ms, max %.3f ms\n", open, lat.size(),
              percentile(lat, 0.5), percentile(lat, 0.99), percentile(lat, 1.0));
}

// A total of the /schedule reply: "retired": 12 -> "12".
std::string schedule_field(httplib::Client& cli, const Setup& s, const std::string& field) {
  auto sched = cli.Get("/schedule", auth(s));
  if (!sched) return "?";
  std::size_t at = sched->body.rfind("\"" + field + "\":");  // the top-level one, after the categories' own
  if (at == std::string::npos) return "?";
  std::string v = sched->body.substr(at + field.size() + 3, 12);
  return v.substr(0, v.find_first_of(",}"));
}

// POST /requests from one client, a new connection (and TLS handshake) each: as curl or
// a client without keep-alive calls.
void new_connections(const Setup& s, int count) {
  std::vector<double> lat;
  int errors = 0;
  for (int i = 0; i < count; ++i) {
    httplib::Client cli = client(s);
    cli.set_keep_alive(false);
    cli.set_tcp_nodelay(true);
    auto t = Clock::now();
    auto r = cli.Post("/requests", auth(s), std::string("{\"task\": \"") + TASKS[i % 2] + "\"}", "application/json");
    lat.push_back(ms_since(t));
    if (!r || r->status != 201) ++errors;
  }
  std::printf("POST /requests, a new connection each, one client, %zu requests: p50 %.3f ms, p99 %.3f ms, max %.3f ms, %d errors\n", lat.size(),
              percentile(lat, 0.5), percentile(lat, 0.99), percentile(lat, 1.0), errors);
}

void load_tests(const Setup& s, int requests, double rate) {
  int errors = 0;
  auto t0 = Clock::now();
  auto lat = submit_load(s, 16, requests, rate, errors);
  double secs = ms_since(t0) / 1000;
  std::printf("POST /requests, 16 clients, %zu requests in %.2f s (%.0f/s): p50 %.3f ms, p99 %.3f ms, max %.3f ms, %d errors\n", lat.size(),
              secs, static_cast<double>(lat.size()) / secs, percentile(lat, 0.5), percentile(lat, 0.99), percentile(lat, 1.0), errors);

  done_to_next(s, 50, 100);

  // 100 live /events streams, read as fast as they come.
  std::atomic<bool> stop{false};
  std::atomic<long> received{0};
  std::vector<std::thread> streams;
  for (int i = 0; i < 100; ++i)
    streams.emplace_back([&] {
      httplib::Client cli = client(s);
      cli.set_read_timeout(2, 0);
      while (!stop) {
        cli.Get("/events", auth(s), [&](const char*, std::size_t n) {
          received += static_cast<long>(n);
          return !stop.load();
        });
      }
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  t0 = Clock::now();
  lat = submit_load(s, 16, requests, rate, errors);
  secs = ms_since(t0) / 1000;
  std::printf("POST /requests with 100 /events streams open: %zu requests in %.2f s (%.0f/s): p50 %.3f ms, p99 %.3f ms, max %.3f ms, %d errors; %ld bytes of events streamed\n",
              lat.size(), secs, static_cast<double>(lat.size()) / secs, percentile(lat, 0.5), percentile(lat, 0.99), percentile(lat, 1.0), errors,
              received.load());
  stop = true;
  for (auto& t : streams) t.join();
  std::printf("server RSS after the load tests: %ld KiB\n", rss_kib(s.pid));
  new_connections(s, 300);
}

// Requests submitted and run to done, in batches of 100, as a robot would: each action
// claimed and reported done.
void memory(const Setup& s, int memory_requests) {
  if (memory_requests <= 0) return;
  httplib::Client cli = client(s);
  cli.set_keep_alive(true);
  cli.set_tcp_nodelay(true);
  drain(cli, s, 10'000'000);
  int submitted = 0;
  long actions = 0;
  auto mt = Clock::now();
  for (int tenth = 1; tenth <= 10; ++tenth) {
    const int mark = memory_requests / 10 * tenth;
    for (; submitted < mark; submitted += 100) {
      for (int i = 0; i < 100; ++i) cli.Post("/requests", auth(s), std::string("{\"task\": \"") + TASKS[i % 2] + "\"}", "application/json");
      actions += drain(cli, s, 100'000);
    }
    const long rss = rss_kib(s.pid);  // before asking for the totals, whose reply takes memory of its own
    const double secs = ms_since(mt) / 1000;
    std::printf("after %d more requests and %ld actions run to done (%.1f s): server RSS %ld KiB; requests %s, retired %s, done %s\n", submitted,
                actions, secs, rss, schedule_field(cli, s, "requests").c_str(), schedule_field(cli, s, "retired").c_str(),
                schedule_field(cli, s, "done").c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: serve_bench PORT TOKEN_FILE SERVER_PID [--requests N] [--rate R] [--memory-requests N] [--only memory] [--flush-probe DIR] "
                 "[--ca FILE]\n");
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each figure as soon as it is measured
  Setup s;
  s.port = std::atoi(argv[1]);
  std::ifstream(argv[2]) >> s.token;
  s.pid = std::atoi(argv[3]);
  int requests = 10'000, memory_requests = 100'000;
  double rate = 1000;
  bool only_memory = false;
  std::string probe_dir;
  for (int i = 4; i + 1 < argc; i += 2) {
    std::string k = argv[i];
    if (k == "--requests") requests = std::atoi(argv[i + 1]);
    if (k == "--rate") rate = std::atof(argv[i + 1]);
    if (k == "--memory-requests") memory_requests = std::atoi(argv[i + 1]);
    if (k == "--only") only_memory = std::string(argv[i + 1]) == "memory";
    if (k == "--flush-probe") probe_dir = argv[i + 1];
    if (k == "--ca") s.ca = argv[i + 1];
  }
  if (!probe_dir.empty()) flush_probe(probe_dir, 300);
  std::printf("over %s\n", s.ca.empty() ? "HTTP" : "HTTPS (the server's certificate checked against the CA file)");
  std::printf("server RSS at start: %ld KiB\n", rss_kib(s.pid));
  if (!only_memory) load_tests(s, requests, rate);
  memory(s, memory_requests);
  return 0;
}
