#include "serve/tls.h"

#include <httplib.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace chop::serve {

namespace {

// OpenSSL's reasons for the last failure, oldest first, and the queue emptied.
std::string openssl_reasons() {
  std::string out;
  while (unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    out += (out.empty() ? "" : "; ") + std::string(buf);
  }
  return out.empty() ? "no reason given" : out;
}

void check_readable(const char* option, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string(option) + " '" + path + "': cannot read it: " + std::strerror(errno));
}

// A key protected by a pass phrase would make OpenSSL ask for it on the terminal: a
// server has nobody to answer, so the key is refused instead.
int no_pass_phrase(char*, int, int, void*) { return 0; }

// Sets `ctx` up with the files; on failure `error` says which file and why.
bool set_up(SSL_CTX& ctx, const std::string& cert_file, const std::string& key_file, std::string& error) {
  ERR_clear_error();
  SSL_CTX_set_min_proto_version(&ctx, TLS1_2_VERSION);
  SSL_CTX_set_options(&ctx, SSL_OP_NO_COMPRESSION | SSL_OP_NO_SESSION_RESUMPTION_ON_RENEGOTIATION);
  SSL_CTX_set_default_passwd_cb(&ctx, no_pass_phrase);
  if (SSL_CTX_use_certificate_chain_file(&ctx, cert_file.c_str()) != 1) {
    error = "--tls-cert '" + cert_file + "': not a PEM certificate (" + openssl_reasons() + ")";
    return false;
  }
  // OpenSSL checks the key against the certificate as it loads it.
  const bool loaded = SSL_CTX_use_PrivateKey_file(&ctx, key_file.c_str(), SSL_FILETYPE_PEM) == 1;
  if (!loaded && ERR_GET_REASON(ERR_peek_last_error()) != X509_R_KEY_VALUES_MISMATCH) {
    error = "--tls-key '" + key_file + "': not a PEM private key without a pass phrase (" + openssl_reasons() + ")";
    return false;
  }
  if (!loaded || SSL_CTX_check_private_key(&ctx) != 1) {
    error = "--tls-key '" + key_file + "': not the key of the certificate in '" + cert_file + "' (" + openssl_reasons() + ")";
    return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<httplib::Server> make_tls_server(const std::string& cert_file, const std::string& key_file) {
  check_readable("--tls-cert", cert_file);
  check_readable("--tls-key", key_file);
  std::string error;
  auto server = std::make_unique<httplib::SSLServer>([&](SSL_CTX& ctx) { return set_up(ctx, cert_file, key_file, error); });
  if (!server->is_valid()) throw std::runtime_error(error.empty() ? "cannot set TLS up: " + openssl_reasons() : error);
  return server;
}

bool is_loopback(const std::string& address) {
  return address == "localhost" || address == "::1" || address == "[::1]" || address.rfind("127.", 0) == 0;
}

}  // namespace chop::serve
