// HTTPS for `chop serve` (--tls-cert, --tls-key): cpp-httplib's SSLServer over OpenSSL,
// with the certificate and key checked first so that a bad file is named.
#pragma once

#include <memory>
#include <string>

namespace httplib {
class Server;
}

namespace chop::serve {

// An HTTPS server with the PEM certificate (chain) `cert_file` and the PEM private key
// `key_file`. Throws std::runtime_error naming the file that cannot be read, is not PEM,
// is protected by a pass phrase, or does not go with the other.
std::unique_ptr<httplib::Server> make_tls_server(const std::string& cert_file, const std::string& key_file);

// 127.0.0.0/8, ::1 and localhost: addresses only this machine reaches.
bool is_loopback(const std::string& address);

}  // namespace chop::serve
