// chop serve: the executive, live, behind an HTTP/1.1 server (src/serve). Built on the
// public executive API (chop/executive.h) alone.
#include <cstdio>
#include <memory>

#include "chop/executive.h"
#include "commands.h"
#include "exit_codes.h"
#include "serve/server.h"
#include "serve_config.h"

namespace chop::tool {

namespace {

struct ServeArgs {
  std::string domain, problem, priorities, durations;
  serve::ServerOptions server;
  int preempt_rank = 1;
  std::string order = "table";
  std::size_t keep_finished = 1000;
  std::vector<std::string> plugins;
  std::vector<std::string> new_credential;  // ROLE NAME
  CLI::App* app = nullptr;
};

}  // namespace

Command serve_command() {
  auto a = std::make_shared<ServeArgs>();
  Command c;
  c.add = [a](CLI::App& app) {
    a->app = app.add_subcommand("serve", "Run the executive live behind an HTTP server: requests from people, actions to the robot's skills, a live page");
    // Required, but for --new-credential. The positionals are checked once everything is
    // parsed (below): CLI11 keeps the last words of a command line for required
    // positionals, which would take NAME from --new-credential ROLE NAME.
    auto* domain = a->app->add_option("domain", a->domain, "Domain file (JSHOP2 or HDDL); required");
    auto* problem = a->app->add_option("problem", a->problem, "JSHOP2 problem file: the initial world, and its tasks are the requests at time 0; required");
    auto* priorities = a->app->add_option("--priorities", a->priorities, "Priority table '(defpriorities ...)'")->required();
    a->app->add_option("--durations", a->durations, "Action durations in seconds '(defdurations name (!operator time)...)'; others last their cost");
    a->app->add_option("--listen", a->server.listen, "Address to listen on")->default_str("127.0.0.1");
    a->app->add_option("--port", a->server.port, "Port; 0 picks a free one (printed)")->default_str("8080");
    a->app->add_option("--journal", a->server.journal, "Append every accepted change to this file before replying; replayed at start");
    a->app->add_option("--token-file", a->server.token_file,
                       "File with one admin's bearer token; created with a new token (mode 0600) when missing. Default, without --tokens: a new file, printed");
    a->app->add_option("--tokens", a->server.tokens_file,
                       "Credentials, one a line 'ROLE NAME sha256:HEX' (ROLE: robot, caregiver, viewer or admin; HEX: the token's SHA-256)");
    a->app->add_option("--new-credential", a->new_credential,
                       "Make a credential: append its line to --tokens FILE and print its token (only it) on standard output, then exit "
                       "(serving nothing; the other options are not used)")
        ->expected(2)
        ->option_text("ROLE NAME")
        ->configurable(false)  // an action, not a setting: no key of --config
        // Runs while CLI11 parses, before it checks what is required: making a credential
        // needs no domain, problem or priorities.
        ->each([priorities](const std::string&) { priorities->required(false); });
    // After --config's file is applied and CLI11's own checks.
    a->app->callback([a, domain, problem] {
      if (!a->new_credential.empty()) return;
      for (CLI::Option* o : {domain, problem})
        if (o->count() == 0) throw CLI::RequiredError(o->get_name());
    });
    auto* cert = a->app->add_option("--tls-cert", a->server.tls_cert, "PEM certificate (chain): serve HTTPS (with --tls-key)");
    auto* key = a->app->add_option("--tls-key", a->server.tls_key, "PEM private key of --tls-cert, without a pass phrase");
    cert->needs(key);
    key->needs(cert);
    a->app->add_option("--lease-min", a->server.lease_min, "Shortest lease of an action, in seconds")->default_str("30");
    a->app->add_option("--lease-factor", a->server.lease_factor, "An action's lease is this many times its expected duration (at least --lease-min)")->default_str("3");
    a->app->add_option("--threads", a->server.threads, "Connections served at once (at least 20); each live /events stream holds one, and a quarter (at least 16) is kept for calls")->default_str("160");
    a->app->add_option("--order", a->order,
                       "Inside each category, table: shorter table time first; optimal: at each replan, least total lateness, "
                       "then least total waiting, from where the robot is (as chop run --order optimal). Replay a journal with "
                       "the order it was written with")
        ->check(CLI::IsMember({"table", "optimal"}))
        ->default_str("table");
    a->app->add_option("--preempt-rank", a->preempt_rank, "Categories with this rank or better preempt the running task (0: none)")->default_str("1");
    a->app->add_option("--keep-finished", a->keep_finished,
                       "Finished requests kept in the working set (GET /requests, /schedule rows); older ones are retired: "
                       "GET /requests/{id} answers 410, the schedule's totals still count them, the journal keeps them. 0: keep all")
        ->default_str("1000");
    a->app->add_option("--plugin", a->plugins, "Shared library exporting chop_register() with user functions and comparators");
    a->app->footer(
        "Routes: POST/GET /requests, GET/DELETE /requests/{id}, POST /actions/next, POST /actions/{id}/done|failed,\n"
        "POST /world, GET /plan, GET /schedule, GET /task-kinds, GET /events (server-sent events), GET /axis, GET /me,\n"
        "GET /health, GET / (live page), POST /login, POST /logout.\n"
        "Every route but GET /health needs 'Authorization: Bearer TOKEN'; a token's role (robot, caregiver, viewer, admin) says\n"
        "which routes it may call (403 otherwise). Without --tls-cert/--tls-key, an address other than loopback gets a warning:\n"
        "tokens travel in clear. Contract: docs/serve-api.yaml; details: docs/serve.md.\n"
        "  chop serve --new-credential robot r1 --tokens FILE    prints a new token, appends 'robot r1 sha256:...' to FILE\n"
        "Exit codes: 0 stopped by SIGINT/SIGTERM, 20 input error (files, journal, tokens, TLS files), 30 cannot listen\n"
        "(or a wrong command line), 40 journal write failed.");
  };
  c.selected = [a] { return a->app->parsed(); };
  c.run = [a]() -> int {
    // Only --tokens matters then (from the command line or --config's `tokens`).
    if (!a->new_credential.empty()) return serve::print_new_credential(a->new_credential[0], a->new_credential[1], a->server.tokens_file);
    Executive ex;
    try {
      ex.load_domain_file(a->domain);
      ex.load_problem_file(a->problem);
      ex.load_priorities_file(a->priorities);
      if (!a->durations.empty()) ex.load_durations_file(a->durations);
      if (!load_plugins(a->plugins, ex.functions())) return USAGE_ERROR;
      ExecutiveOptions options;
      options.preempt_rank = a->preempt_rank;
      options.order = a->order == "optimal" ? RequestOrder::OPTIMAL : RequestOrder::TABLE;
      options.keep_log = false;  // the server keeps recent events for /events; the journal keeps the rest
      options.keep_finished = a->keep_finished;  // memory stays bounded however long the server runs
      return serve::run_server(ex, options, a->server);
    } catch (const Error& e) {
      print_diagnostics(ex.warnings());
      print_diagnostics({e.diagnostic()});
      return INPUT_ERROR;
    }
  };
  return with_config_option(std::move(c), "serve");
}

}  // namespace chop::tool
