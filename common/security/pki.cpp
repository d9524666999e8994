#include "security/pki.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

namespace tp::security {

void KeyFree::operator()(evp_pkey_st* k) const {
  EVP_PKEY_free(k);
}
void CertFree::operator()(x509_st* c) const {
  X509_free(c);
}

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
struct P7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
struct NameFree {
  void operator()(X509_NAME* n) const { X509_NAME_free(n); }
};
struct BnFree {
  void operator()(BIGNUM* b) const { BN_free(b); }
};

/// OpenSSL's queued errors as one line, emptying the queue.
std::string ssl_errors() {
  std::string out;
  unsigned long e;
  while ((e = ERR_get_error()) != 0) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    out += (out.empty() ? "" : "; ") + std::string(buf);
  }
  return out.empty() ? "no OpenSSL error queued" : out;
}

[[noreturn]] void fail(const std::string& what) {
  throw PkiError(what + ": " + ssl_errors());
}

Bio mem_bio() {
  Bio b(BIO_new(BIO_s_mem()));
  if (!b) fail("BIO_new");
  return b;
}
Bio mem_bio(const std::string& text) {
  Bio b(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!b) fail("BIO_new_mem_buf");
  return b;
}
std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// Distinguished names as RFC 2253 strings ("CN=control.vehicle,O=trackpilot"): the most
// specific part first, the reverse of the order of the entries in the certificate. That is the
// form Fast DDS's permissions <subject_name> must have (it rejects the other order).
std::unique_ptr<X509_NAME, NameFree> parse_name(const std::string& dn) {
  std::vector<std::pair<std::string, std::string>> rdns;
  std::stringstream s(dn);
  std::string rdn;
  while (std::getline(s, rdn, ',')) {
    const auto eq = rdn.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == rdn.size())
      throw PkiError("bad distinguished name '" + dn + "': '" + rdn + "' is not FIELD=value");
    rdns.emplace_back(rdn.substr(0, eq), rdn.substr(eq + 1));
  }
  if (rdns.empty()) throw PkiError("empty distinguished name");
  std::unique_ptr<X509_NAME, NameFree> name(X509_NAME_new());
  for (auto it = rdns.rbegin(); it != rdns.rend(); ++it) {
    if (X509_NAME_add_entry_by_txt(name.get(), it->first.c_str(), MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(it->second.c_str()), -1,
                                   -1, 0) != 1)
      fail("bad distinguished name field '" + it->first + "' in '" + dn + "'");
  }
  return name;
}

std::string name_text(const X509_NAME* name) {
  std::string out;
  for (int i = X509_NAME_entry_count(name) - 1; i >= 0; --i) {
    const X509_NAME_ENTRY* e = X509_NAME_get_entry(name, i);
    const int nid = OBJ_obj2nid(X509_NAME_ENTRY_get_object(e));
    unsigned char* utf8 = nullptr;
    const int n = ASN1_STRING_to_UTF8(&utf8, X509_NAME_ENTRY_get_data(e));
    if (n < 0) fail("ASN1_STRING_to_UTF8");
    out += (out.empty() ? "" : ",") + std::string(OBJ_nid2sn(nid)) + "=" +
           std::string(reinterpret_cast<char*>(utf8), static_cast<std::size_t>(n));
    OPENSSL_free(utf8);
  }
  return out;
}

std::time_t asn1_time(const ASN1_TIME* t) {
  struct tm tm {};
  if (ASN1_TIME_to_tm(t, &tm) != 1) fail("ASN1_TIME_to_tm");
  return timegm(&tm);
}

void add_ext(X509* cert, X509V3_CTX* ctx, int nid, const char* value) {
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, ctx, nid, value);
  if (!ext) fail(std::string("extension ") + OBJ_nid2sn(nid) + "=" + value);
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  if (ok != 1) fail("X509_add_ext");
}

}  // namespace

Key generate_key() {
  Key k(EVP_EC_gen("P-256"));
  if (!k) fail("EC P-256 key generation");
  return k;
}

Cert issue_cert(const CertRequest& req, const Key& public_key, const x509_st* issuer,
                const Key& issuer_key) {
  if (req.not_after <= req.not_before)
    throw PkiError("certificate '" + req.subject + "': not_after must be after not_before");
  Cert cert(X509_new());
  if (!cert) fail("X509_new");
  X509* x = cert.get();
  X509_set_version(x, 2);
  std::unique_ptr<BIGNUM, BnFree> serial(BN_new());
  if (!serial || BN_rand(serial.get(), 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) != 1 ||
      !BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(x)))
    fail("certificate serial number");
  if (!ASN1_TIME_set(X509_getm_notBefore(x), req.not_before) ||
      !ASN1_TIME_set(X509_getm_notAfter(x), req.not_after))
    fail("certificate validity");
  if (X509_set_pubkey(x, public_key.get()) != 1) fail("X509_set_pubkey");
  auto subject = parse_name(req.subject);
  if (X509_set_subject_name(x, subject.get()) != 1) fail("X509_set_subject_name");
  const X509_NAME* issuer_name = issuer ? X509_get_subject_name(issuer) : subject.get();
  if (X509_set_issuer_name(x, issuer_name) != 1) fail("X509_set_issuer_name");
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer ? const_cast<X509*>(issuer) : x, x, nullptr, nullptr, 0);
  if (req.is_ca) {
    add_ext(x, &ctx, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature: a CA signs the governance and permissions documents itself (S/MIME).
    add_ext(x, &ctx, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_ext(x, &ctx, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(x, &ctx, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_ext(x, &ctx, NID_subject_key_identifier, "hash");
  if (issuer) add_ext(x, &ctx, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(x, issuer_key.get(), EVP_sha256()) == 0) fail("X509_sign");
  return cert;
}

CertInfo cert_info(const x509_st* cert) {
  CertInfo i;
  i.subject = name_text(X509_get_subject_name(cert));
  i.issuer = name_text(X509_get_issuer_name(cert));
  i.not_before = asn1_time(X509_get0_notBefore(cert));
  i.not_after = asn1_time(X509_get0_notAfter(cert));
  std::unique_ptr<BIGNUM, BnFree> bn(ASN1_INTEGER_to_BN(X509_get0_serialNumber(cert), nullptr));
  char* hex = bn ? BN_bn2hex(bn.get()) : nullptr;
  if (hex) {
    i.serial_hex = hex;
    OPENSSL_free(hex);
  }
  i.is_ca = X509_check_ca(const_cast<X509*>(cert)) != 0;
  return i;
}

std::string subject_of(const x509_st* cert) {
  return name_text(X509_get_subject_name(cert));
}

std::string to_pem(const Key& key) {
  auto b = mem_bio();
  if (PEM_write_bio_PrivateKey(b.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr) != 1)
    fail("PEM_write_bio_PrivateKey");
  return bio_text(b.get());
}

std::string to_pem(const x509_st* cert) {
  auto b = mem_bio();
  if (PEM_write_bio_X509(b.get(), const_cast<X509*>(cert)) != 1) fail("PEM_write_bio_X509");
  return bio_text(b.get());
}

Key key_from_pem(const std::string& pem) {
  auto b = mem_bio(pem);
  Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!k) fail("reading a private key");
  return k;
}

Cert cert_from_pem(const std::string& pem) {
  auto b = mem_bio(pem);
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) fail("reading a certificate");
  return c;
}

std::string smime_sign(const std::string& text, const x509_st* signer, const Key& signer_key) {
  // As `openssl smime -sign -text`: detached (the document stays readable), text/plain.
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  auto in = mem_bio(text);
  std::unique_ptr<PKCS7, P7Free> p7(
      PKCS7_sign(const_cast<X509*>(signer), signer_key.get(), nullptr, in.get(), flags));
  if (!p7) fail("PKCS7_sign");
  auto out = mem_bio();
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) fail("SMIME_write_PKCS7");
  return bio_text(out.get());
}

std::string smime_verify(const std::string& smime, const x509_st* ca) {
  auto in = mem_bio(smime);
  BIO* content_raw = nullptr;
  std::unique_ptr<PKCS7, P7Free> p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) fail("not an S/MIME document");
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), const_cast<X509*>(ca)) != 1)
    fail("X509_STORE_add_cert");
  auto out = mem_bio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    fail("signature does not verify");
  return bio_text(out.get());
}

void verify_cert(const x509_st* cert, const x509_st* ca, std::time_t at) {
  verify_cert_chain(cert, ca, at, true);
}

void verify_cert_chain(const x509_st* cert, const x509_st* ca, std::time_t at, bool check_time) {
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  std::unique_ptr<X509_STORE_CTX, StoreCtxFree> ctx(X509_STORE_CTX_new());
  if (!store || !ctx || X509_STORE_add_cert(store.get(), const_cast<X509*>(ca)) != 1 ||
      X509_STORE_CTX_init(ctx.get(), store.get(), const_cast<X509*>(cert), nullptr) != 1)
    fail("X509_STORE_CTX_init");
  if (check_time)
    X509_STORE_CTX_set_time(ctx.get(), 0, at);
  else
    X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_NO_CHECK_TIME);
  if (X509_verify_cert(ctx.get()) != 1)
    throw PkiError(X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw PkiError("cannot read " + path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text, bool secret) {
  const std::string tmp = path + ".tmp";
  const mode_t old = umask(secret ? 0077 : 0022);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    umask(old);
    if (!f) throw PkiError("cannot write " + tmp);
    f << text;
    if (!f.flush()) throw PkiError("cannot write " + tmp);
  }
  if (chmod(tmp.c_str(), secret ? 0600 : 0644) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw PkiError("cannot write " + path);
}

std::string iso_utc(std::time_t t) {
  struct tm tm {};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::time_t parse_utc(const std::string& text) {
  struct tm tm {};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  if (!end || *end) {
    tm = {};
    end = strptime(text.c_str(), "%Y-%m-%d", &tm);
  }
  if (!end || *end)
    throw PkiError("bad date '" + text + "' (want YYYY-MM-DD or YYYY-MM-DDTHH:MM:SS, UTC)");
  return timegm(&tm);
}

}  // namespace tp::security
