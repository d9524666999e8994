// tp::security::pki — the few X.509 and S/MIME operations a DDS Security keystore needs, on the
// OpenSSL 3 library: EC P-256 keys, CA and identity certificates with explicit validity, and
// S/MIME signatures of the governance and permissions documents in the form the OMG DDS
// Security builtin plugins read (detached, text/plain, as `openssl smime -sign -text` writes).
#pragma once

#include <ctime>
#include <memory>
#include <stdexcept>
#include <string>

struct evp_pkey_st;
struct x509_st;

namespace tp::security {

struct PkiError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct KeyFree {
  void operator()(evp_pkey_st* k) const;
};
struct CertFree {
  void operator()(x509_st* c) const;
};
using Key = std::unique_ptr<evp_pkey_st, KeyFree>;
using Cert = std::unique_ptr<x509_st, CertFree>;

/// A new EC key on the NIST P-256 curve (what the builtin PKI-DH plugin's ECDSA-SHA256 expects).
Key generate_key();

/// What a certificate says about itself. Times are seconds since the epoch (UTC).
struct CertInfo {
  std::string subject;  ///< RFC 2253 form, e.g. "CN=control.vehicle,O=trackpilot"
  std::string issuer;
  std::time_t not_before = 0;
  std::time_t not_after = 0;
  std::string serial_hex;
  bool is_ca = false;
};

struct CertRequest {
  std::string subject;  ///< RFC 2253: "CN=control.vehicle,O=trackpilot" (most specific first)
  std::time_t not_before = 0;
  std::time_t not_after = 0;
  bool is_ca = false;
};

/// Issues a certificate for `public_key` signed by `issuer_key` (ECDSA with SHA-256). With
/// `issuer` null the certificate is self-signed (a CA's own). The serial number is random.
Cert issue_cert(const CertRequest& req, const Key& public_key, const x509_st* issuer,
                const Key& issuer_key);

CertInfo cert_info(const x509_st* cert);

std::string to_pem(const Key& key);
std::string to_pem(const x509_st* cert);
Key key_from_pem(const std::string& pem);
Cert cert_from_pem(const std::string& pem);

/// `text` signed by `signer` (its certificate and key) as S/MIME: detached signature,
/// text/plain content, SHA-256.
std::string smime_sign(const std::string& text, const x509_st* signer, const Key& signer_key);

/// Verifies an S/MIME document against the CA certificate `ca` (the signer must be `ca` itself
/// or issued by it). Returns the signed text; throws PkiError with OpenSSL's reason otherwise.
std::string smime_verify(const std::string& smime, const x509_st* ca);

/// Verifies that `cert` was issued by `ca` and is valid at `at` (throws PkiError naming why not).
void verify_cert(const x509_st* cert, const x509_st* ca, std::time_t at);
/// As verify_cert; with `check_time` false only the signature and the chain are checked.
void verify_cert_chain(const x509_st* cert, const x509_st* ca, std::time_t at, bool check_time);

/// RFC 2253 subject of `cert` ("CN=...,O=...", most specific first), the form Fast DDS's
/// permissions documents compare (<subject_name>); the same string cert_info().subject gives.
std::string subject_of(const x509_st* cert);

/// Reads a whole file; throws PkiError naming the path.
std::string read_text(const std::string& path);
/// Writes `text` to `path` with permissions 0600 (private keys) or 0644, replacing it.
void write_text(const std::string& path, const std::string& text, bool secret);

/// "2026-12-19T10:00:00" (UTC): the date format of a permissions document's <validity>.
std::string iso_utc(std::time_t t);
/// Parses "YYYY-MM-DD" or "YYYY-MM-DDTHH:MM:SS" (UTC); throws PkiError.
std::time_t parse_utc(const std::string& text);

}  // namespace tp::security
